// Unit tests of the shared-memory segment: layout, exact round trip of field slots,
// permissions, refusal of incompatible segments, removal of stale segments.
#include "common/coupling/segment.hpp"

#include <boost/interprocess/shared_memory_object.hpp>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace blast::coupling {
namespace {

SegmentLayout layout_for(std::int64_t nx, std::int64_t ny) {
  SegmentLayout l;
  l.participants = {"gas", "solid"};
  const auto nodes = static_cast<std::size_t>((nx + 1) * (ny + 1));
  l.fields = {{"pressure", 0, nodes}, {"solid_volume", 1, nodes}};
  l.grid = {nx, ny, -1.0, -1.0, 2.0 / static_cast<double>(nx), 1.0};
  l.start_time = 0.0;
  l.end_time = 1e-3;
  return l;
}

TEST(Segment, FieldsRoundTripExactlyFrom1x1To400x400) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> value(-1e12, 1e12);
  for (std::int64_t n : {1, 2, 3, 24, 100, 257, 400}) {
    Segment owner = Segment::create(layout_for(n, n));
    Segment writer = Segment::attach(owner.name());  // separate mappings, as in two processes
    Segment reader = Segment::attach(owner.name());
    for (int f = 0; f < 2; ++f) {
      for (int s = 0; s < 2; ++s) {
        auto w = writer.slot(f, s);
        ASSERT_EQ(w.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
        ASSERT_EQ(reinterpret_cast<std::uintptr_t>(w.data()) % kSlotAlignment, 0u);
        std::vector<double> sent(w.size());
        for (auto& v : sent) v = value(rng);
        sent.front() = -0.0;
        sent.back() = std::numeric_limits<double>::denorm_min();
        std::copy(sent.begin(), sent.end(), w.begin());
        auto r = reader.slot(f, s);
        ASSERT_EQ(std::memcmp(r.data(), sent.data(), sent.size() * sizeof(double)), 0)
            << n << "x" << n << " field " << f << " slot " << s;
      }
    }
    // The four slots do not overlap: each still holds its own values.
    EXPECT_NE(reader.slot(0, 0)[0], reader.slot(0, 1)[1]);
  }
}

TEST(Segment, IsPrivateToTheUserAndNamedAfterTheCoupler) {
  Segment seg = Segment::create(layout_for(2, 2));
  EXPECT_EQ(seg.name().rfind(Segment::prefix(), 0), 0u);
  EXPECT_NE(seg.name().find("-" + std::to_string(::getpid()) + "-"), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat(("/dev/shm/" + seg.name()).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(seg.header().creator_pid, ::getpid());
  EXPECT_EQ(seg.find_participant("solid"), 1);
  EXPECT_EQ(seg.find_field("pressure"), 0);
  EXPECT_EQ(seg.find_field("porosity"), -1);
}

TEST(Segment, TwoSegmentsHaveDifferentNames) {
  Segment a = Segment::create(layout_for(1, 1));
  Segment b = Segment::create(layout_for(1, 1));
  EXPECT_NE(a.name(), b.name());
}

TEST(Segment, CreatorRemovesItOnDestruction) {
  std::string name;
  {
    Segment seg = Segment::create(layout_for(1, 1));
    name = seg.name();
    EXPECT_TRUE(Segment::exists(name));
  }
  EXPECT_FALSE(Segment::exists(name));
}

TEST(Segment, RefusesAnotherProtocolVersion) {
  Segment seg = Segment::create(layout_for(1, 1));
  LayoutExpectation other;
  other.protocol_version = kProtocolVersion + 1;
  try {
    Segment::attach(seg.name(), other);
    FAIL() << "attach accepted another protocol version";
  } catch (const ProtocolError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("protocol version mismatch"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(kProtocolVersion + 1)), std::string::npos) << msg;
  }
}

TEST(Segment, RefusesAnotherLayout) {
  Segment seg = Segment::create(layout_for(1, 1));
  LayoutExpectation other;
  other.control_bytes = sizeof(ControlBlock) + 64;
  try {
    Segment::attach(seg.name(), other);
    FAIL() << "attach accepted another control block size";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("layout mismatch: the segment's control block"),
              std::string::npos)
        << e.what();
  }
}

TEST(Segment, RefusesSomethingThatIsNotASegment) {
  namespace bip = boost::interprocess;
  const std::string name = Segment::prefix() + std::to_string(::getpid()) + "-notasegment";
  bip::shared_memory_object shm(bip::create_only, name.c_str(), bip::read_write);
  shm.truncate(sizeof(SegmentHeader) + 128);
  EXPECT_THROW(
      {
        try {
          Segment::attach(name);
        } catch (const ProtocolError& e) {
          EXPECT_NE(std::string(e.what()).find("bad magic"), std::string::npos);
          throw;
        }
      },
      ProtocolError);
  bip::shared_memory_object::remove(name.c_str());
  EXPECT_THROW(Segment::attach(name), ProtocolError);  // no longer exists
}

TEST(Segment, StaleSegmentsOfDeadCreatorsAreRemovedOthersKept) {
  // Its own namespace: couplers of tests running meanwhile must not clean up first.
  ::setenv("BLAST_SEGMENT_NAMESPACE", ("unitstale" + std::to_string(::getpid())).c_str(), 1);
  const std::string default_prefix = "blastsim-" + std::to_string(::getuid()) + "-";
  EXPECT_NE(Segment::prefix(), default_prefix);
  // A process that has exited stands for a coupler killed with -9.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  namespace bip = boost::interprocess;
  const std::string stale = Segment::prefix() + std::to_string(dead) + "-00000000deadbeef";
  { bip::shared_memory_object shm(bip::create_only, stale.c_str(), bip::read_write); }
  Segment live = Segment::create(layout_for(1, 1));

  const auto removed = Segment::remove_stale();
  EXPECT_NE(std::find(removed.begin(), removed.end(), stale), removed.end());
  EXPECT_FALSE(Segment::exists(stale));
  EXPECT_TRUE(Segment::exists(live.name()));
  ::unsetenv("BLAST_SEGMENT_NAMESPACE");
}

TEST(Segment, RunsOfAnotherNamespaceAreNotTakenForStale) {
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  namespace bip = boost::interprocess;
  ::setenv("BLAST_SEGMENT_NAMESPACE", "other", 1);
  const std::string theirs = Segment::prefix() + std::to_string(dead) + "-00000000feedbeef";
  { bip::shared_memory_object shm(bip::create_only, theirs.c_str(), bip::read_write); }
  ::unsetenv("BLAST_SEGMENT_NAMESPACE");
  const auto removed = Segment::remove_stale();  // the default namespace's clean-up
  EXPECT_EQ(std::find(removed.begin(), removed.end(), theirs), removed.end());
  EXPECT_TRUE(Segment::exists(theirs));
  bip::shared_memory_object::remove(theirs.c_str());
}

}  // namespace
}  // namespace blast::coupling
