// common/io/state_file.hpp: a state written is read back bit for bit; a short, corrupt,
// foreign or differently shaped file is refused with StateFileError naming the file and the
// record, never read past its end.
#include "common/io/state_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace blast::io {
namespace {

namespace fs = std::filesystem;

const StateHeader kHeader{"TEST", 3, 0x1234abcdull, 1.25e-4};

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("blast_state_" + std::to_string(::getpid()) + "_" + name);
}

std::string read_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& f, const std::string& bytes) {
  std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
}

/// A file with a vector, a scalar, an integer and a flag.
fs::path sample(const std::string& name) {
  StateWriter w(kHeader);
  const std::vector<double> v{1.0, -0.0, std::numeric_limits<double>::denorm_min(), 3.5e300};
  w.put("values", v);
  w.put("scalar", 0.1);
  w.put_int("count", -7);
  w.put_flag("flag", true);
  const fs::path f = temp_file(name);
  w.commit(f);
  return f;
}

/// The message of the StateFileError that reading `f` as the sample throws ("" if none).
std::string refusal(const fs::path& f, const StateHeader& expect = kHeader) {
  try {
    StateReader r(f, expect);
    std::vector<double> v;
    r.get("values", v, 4);
    r.get_double("scalar");
    r.get_int("count");
    r.get_flag("flag");
    r.finish();
  } catch (const StateFileError& e) {
    return e.what();
  }
  return "";
}

TEST(StateFile, ReadsBackWhatWasWrittenBitForBit) {
  const fs::path f = sample("roundtrip");
  EXPECT_FALSE(fs::exists(f.string() + ".tmp"));
  StateReader r(f, kHeader);
  EXPECT_EQ(r.time(), kHeader.time);
  std::vector<double> v;
  r.get("values", v, 4);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[2], std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::signbit(v[1]));
  EXPECT_EQ(r.get_double("scalar"), 0.1);
  EXPECT_EQ(r.get_int("count"), -7);
  EXPECT_TRUE(r.get_flag("flag"));
  r.finish();
  fs::remove(f);
}

TEST(StateFile, EveryTruncationIsRefusedNamingTheFile) {
  const fs::path f = sample("truncated");
  const std::string bytes = read_bytes(f);
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    write_bytes(f, bytes.substr(0, n));
    const std::string msg = refusal(f);
    ASSERT_NE(msg.find(f.string()), std::string::npos) << n << " bytes: '" << msg << "'";
  }
  fs::remove(f);
}

TEST(StateFile, AFlippedBitIsRefusedByTheChecksum) {
  const fs::path f = sample("corrupt");
  std::string bytes = read_bytes(f);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_bytes(f, bytes);
  EXPECT_NE(refusal(f).find("checksum"), std::string::npos) << refusal(f);
  fs::remove(f);
}

TEST(StateFile, AForeignOrOtherSceneFileIsRefusedNamingTheHeaderField) {
  const fs::path f = sample("foreign");
  StateHeader other = kHeader;
  other.magic = "OTHER";
  EXPECT_NE(refusal(f, other).find("magic"), std::string::npos) << refusal(f, other);
  other = kHeader;
  other.version = 4;
  EXPECT_NE(refusal(f, other).find("version"), std::string::npos) << refusal(f, other);
  other = kHeader;
  other.scene_hash = 1;
  EXPECT_NE(refusal(f, other).find("scene_hash"), std::string::npos) << refusal(f, other);
  fs::remove(f);
}

TEST(StateFile, AWrongRecordNameTypeOrCountIsRefusedNamingTheRecord) {
  const fs::path f = sample("shape");
  {
    StateReader r(f, kHeader);
    std::vector<double> v;
    try {
      r.get("values", v, 5);
      FAIL() << "a count of 4 read as 5";
    } catch (const StateFileError& e) {
      EXPECT_NE(std::string(e.what()).find("values: 4 values, this scene needs 5"),
                std::string::npos)
          << e.what();
    }
  }
  {
    StateReader r(f, kHeader);
    EXPECT_THROW(r.get_double("other"), StateFileError);  // the first record is "values"
  }
  {
    StateReader r(f, kHeader);
    std::vector<std::int64_t> v;
    EXPECT_THROW(r.get("values", v, 4), StateFileError);  // f64, not i64
  }
  {
    StateReader r(f, kHeader);
    std::vector<double> v;
    r.get("values", v, 4);
    EXPECT_THROW(r.finish(), StateFileError);  // three records left
  }
  fs::remove(f);
}

TEST(StateFile, AHostileCountWithAValidChecksumIsRefusedBeforeAnyAllocation) {
  // a forged record announcing 2^60 doubles, checksum recomputed: refused by the length check
  StateWriter w(kHeader);
  w.put("values", std::vector<double>{1.0});
  const fs::path f = temp_file("hostile");
  w.commit(f);
  std::string bytes = read_bytes(f);
  const std::size_t count_at = 32 + 4 + std::strlen("values") + 1;
  const std::uint64_t huge = std::uint64_t{1} << 60;
  std::memcpy(bytes.data() + count_at, &huge, sizeof(huge));
  std::uint64_t h = 0xcbf29ce484222325ull;  // fnv1a64 of everything before the trailer
  for (std::size_t i = 0; i + 12 < bytes.size(); ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 0x100000001b3ull;
  }
  std::memcpy(bytes.data() + bytes.size() - 8, &h, sizeof(h));
  write_bytes(f, bytes);
  StateReader r(f, kHeader);
  try {
    (void)r.get_any("values");
    FAIL() << "2^60 values accepted";
  } catch (const StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("values announced"), std::string::npos) << e.what();
  }
  fs::remove(f);
}

TEST(StateFile, AMissingFileIsRefusedNamingIt) {
  const fs::path f = temp_file("missing");
  EXPECT_NE(refusal(f).find(f.string()), std::string::npos);
}

}  // namespace
}  // namespace blast::io
