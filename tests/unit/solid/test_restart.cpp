// The solid's restart state (solid_solver/restart/, docs/COUPLING.md "Restart"): the borehole
// block of configs/verification/borehole-block.json (fracture, contact with friction 0.6, wet
// cracks) is run until nodes have split and contact searches, saved, and run on M steps (A);
// a model built afresh from the same scene is loaded from the file and run the same M steps
// (B): A and B agree bit for bit (positions, velocities, forces, diagnostics, crack band,
// counters). The same from a state with eroded triangles. A short, corrupt, foreign or
// another scene's file is refused with a restart::Error naming the file and what is wrong.
#include "common/io/h5_file.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/output.hpp"
#include "solid_solver/restart/file.hpp"
#include "solid_solver/restart/model.hpp"
#include "tests/verification/fracture/scene_model.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace blast::solid::restart {
namespace {

namespace fs = std::filesystem;
constexpr std::uint64_t kScene = 0x5eed;  ///< the scene hash of the tests' files

nlohmann::json borehole_block() {
  std::ifstream in(BLAST_SOURCE_DIR "/configs/verification/borehole-block.json");
  EXPECT_TRUE(in.good()) << "configs/verification/borehole-block.json";
  return nlohmann::json::parse(in).at("solid");
}

/// A model of the scene as solid_solver builds it, its prescribed load on the wetted edges,
/// the erosion of main's loop and the time.
struct Block {
  Model m;
  std::unique_ptr<fem::Erosion> erosion;
  double t = 0;
  std::uint64_t steps = 0;

  /// `erode`: with main's erosion (else the triangles are eroded by hand).
  explicit Block(const nlohmann::json& solid, bool erode = true)
      : m(testing::model_from_scene(solid)) {
    attach_load(m, std::make_unique<loads::UniformPressureLoad>(m.wetted, m.prescribed));
    if (erode) erosion = std::make_unique<fem::Erosion>(*m.solid, m.erosion);
  }
  void start() { m.solid->compute_forces(0, true); }
  /// `n` steps as main takes them: the bound of the current state, the split pass after
  /// each step, the erosion every 8th.
  void run(int n) {
    fem::Solid& s = *m.solid;
    for (int k = 0; k < n; ++k) {
      const double dt = m.safety * s.critical_time_step();
      s.step(dt, t + dt, true);
      t += dt;
      if (++steps % 8 == 0 && erosion) erosion->apply(s, t, steps);
      m.fracture()->split(t);
    }
  }
  void save(const fs::path& file) const {
    Writer w;
    restart::save(w, m);
    if (erosion) erosion->save(w);
    w.scalar<std::uint64_t>("test.steps", steps);
    write_file(file, {kScene, t, m.solid->nodes(), m.solid->triangles()}, w);
  }
  void load(const fs::path& file) {
    Header h;
    Reader r = read_file(file, kScene, h);
    restart::load(r, m);
    if (erosion) erosion->load(r, *m.solid);
    steps = r.scalar<std::uint64_t>("test.steps");
    r.finish();
    t = h.time;
  }
};

/// Everything the next steps could change, as bits.
std::vector<double> outcome(const Block& run) {
  const fem::Solid& s = *run.m.solid;
  std::vector<double> v;
  for (const auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.fex, &s.fey, &s.mass})
    v.insert(v.end(), a->begin(), a->end());
  const fem::Diagnostics d = s.diagnostics();
  v.insert(v.end(),
           {d.kinetic, d.kinetic_midstep, d.strain, d.external_work, d.damping_work, d.dissipated,
            d.eroded, d.momentum_x, d.momentum_y, d.max_speed, d.contact, d.friction_work,
            d.wall_impulse_x, d.wall_impulse_y, static_cast<double>(d.contact_pairs), run.t});
  const fracture::Fracture& f = *run.m.fracture();
  for (const auto* a : {&f.cracks().strain, &f.cracks().strain_max, &f.cracks().dissipated})
    v.insert(v.end(), a->begin(), a->end());
  v.insert(v.end(), {static_cast<double>(f.split_nodes()), static_cast<double>(f.crack_faces()),
                     static_cast<double>(f.wetted().size()),
                     static_cast<double>(run.m.contact()->statistics().rebuilds),
                     static_cast<double>(run.erosion ? run.erosion->count() : 0)});
  return v;
}

/// Index of the first value whose bits differ (-1: none; the size when the sizes differ).
long first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return static_cast<long>(std::min(a.size(), b.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return static_cast<long>(i);
  return -1;
}

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "blast_test_solid_restart";
  fs::create_directories(dir);
  return dir / name;
}

constexpr int kBefore = 1200;  ///< cracks from the hole, nodes split, ~600 pairs in contact
constexpr int kAfter = 120;    ///< steps after the state, with more splits

constexpr int kBeforeErosion = 300;  ///< nodes split, contact on

/// Saves `a` after its steps, runs it on; a fresh model loads the file and runs the same.
void expect_same_after_resume(Block& a, const fs::path& file) {
  a.save(file);
  a.run(kAfter);
  Block b(borehole_block(), a.erosion != nullptr);
  b.load(file);
  b.run(kAfter);
  EXPECT_EQ(first_difference(outcome(a), outcome(b)), -1)
      << "the resumed run differs (index into outcome())";
  EXPECT_EQ(a.m.solid->nodes(), b.m.solid->nodes());
}

TEST(SolidRestart, ResumedRunIsBitwiseTheUninterruptedOne) {
  Block a(borehole_block());
  a.start();
  a.run(kBefore);
  // The state must hold what makes the next steps hard to reproduce, else it checks little.
  ASSERT_GT(a.m.fracture()->split_nodes(), 0u) << "no node split before the state";
  ASSERT_TRUE(a.m.solid->contact_searching()) << "contact is not on at the state";
  ASSERT_GT(a.m.solid->diagnostics().contact_pairs, 100u) << "few pairs in contact at the state";
  const std::size_t split = a.m.fracture()->split_nodes();
  expect_same_after_resume(a, temp_file("resume.state"));
  EXPECT_GT(a.m.fracture()->split_nodes(), split) << "no split after the state";
}

TEST(SolidRestart, StateBeforeContactSwitchesOnResumesBitwise) {
  // No split yet: the contact is attached but has never searched (no Verlet list built).
  Block a(borehole_block());
  a.start();
  a.run(10);
  ASSERT_FALSE(a.m.solid->contact_searching());
  expect_same_after_resume(a, temp_file("early.state"));
}

// Implicit coupling restores the window's checkpoint into the live solid, which may have split
// nodes since: the state then holds fewer nodes than the solid (it was refused as "the state
// of another mesh" when the first implicit run of Example 2 split inside a window).
TEST(SolidRestart, ACheckpointRestoresIntoTheSolidThatSplitSince) {
  Block a(borehole_block());
  a.start();
  a.run(kBefore);
  const fs::path file = temp_file("checkpoint.state");
  const std::size_t nodes = a.m.solid->nodes();
  a.save(file);
  a.run(kAfter);
  const std::vector<double> first = outcome(a);
  ASSERT_GT(a.m.solid->nodes(), nodes) << "no split after the checkpoint";
  a.load(file);
  EXPECT_EQ(a.m.solid->nodes(), nodes);
  a.run(kAfter);
  EXPECT_EQ(first_difference(first, outcome(a)), -1) << "the repeated steps differ";
}

TEST(SolidRestart, ResumedRunWithErodedTrianglesIsBitwiseTheSame) {
  Block a(borehole_block(), false);
  a.start();
  a.run(kBeforeErosion);
  // Three cracked triangles eroded by hand (the erosion's step does the same,
  // solid_solver/fem/erosion.hpp).
  fem::Solid& s = *a.m.solid;
  std::size_t eroded = 0;
  for (std::size_t e = 0; e < s.triangles() && eroded < 3; ++e)
    if (a.m.fracture()->cracks().state[e] == fracture::Cracks::cracked) s.erode(e), ++eroded;
  ASSERT_EQ(eroded, 3u);
  s.refresh_boundary_forces(a.t);
  expect_same_after_resume(a, temp_file("eroded.state"));
  EXPECT_GT(a.m.solid->diagnostics().eroded, 0.0);
}

/// A state file of the borehole block after a few steps.
fs::path small_state(const std::string& name) {
  Block a(borehole_block());
  a.start();
  a.run(10);
  const fs::path file = temp_file(name);
  a.save(file);
  return file;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Loading `file` into a fresh borehole block throws restart::Error naming the file and
/// holding `what`.
void expect_refused(const fs::path& file, const std::string& what) {
  Block b(borehole_block());
  try {
    b.load(file);
    ADD_FAILURE() << file << " was accepted; expected a refusal with '" << what << "'";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
  }
}

TEST(SolidRestart, ShortFilesAreRefused) {
  const fs::path good = small_state("good.state");
  const std::string bytes = read_bytes(good);
  const fs::path cut = temp_file("cut.state");
  for (const std::size_t n : {std::size_t{0}, std::size_t{10}, std::size_t{63}}) {
    write_bytes(cut, bytes.substr(0, n));
    expect_refused(cut, "the header alone");
  }
  for (const std::size_t n :
       {std::size_t{64}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    write_bytes(cut, bytes.substr(0, n));
    expect_refused(cut, "truncated");
  }
  expect_refused(temp_file("missing.state"), "cannot open");
}

TEST(SolidRestart, CorruptAndForeignFilesAreRefused) {
  const fs::path good = small_state("good2.state");
  const std::string bytes = read_bytes(good);
  const fs::path bad = temp_file("bad.state");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  write_bytes(bad, flipped);
  expect_refused(bad, "checksum");
  std::string magic = bytes;
  magic[0] = 'X';
  write_bytes(bad, magic);
  expect_refused(bad, "not a solid restart state");
  std::string version = bytes;
  version[8] = static_cast<char>(version[8] + 1);
  write_bytes(bad, version);
  expect_refused(bad, "format version");
  Header h;
  EXPECT_THROW(read_file(good, kScene + 1, h), Error) << "another scene's state";
  try {
    read_file(good, kScene + 1, h);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
}

TEST(SolidRestart, AnotherModelsStateIsRefusedByRecord) {
  // A valid file (checksum, header) of another mesh: the first record that does not fit the
  // model is named.
  nlohmann::json other = borehole_block();
  other["mesh"]["element_size"] = 0.05;
  Block a(other);
  a.start();
  a.run(5);
  const fs::path file = temp_file("other.state");
  a.save(file);
  expect_refused(file, "solid.mesh.x: holds");
}

TEST(SolidRestart, ResumedOutputsDropTheLaterOnes) {
  // Two outputs, the state, one more output (after the state's time, as a killed run leaves
  // it): the resumed outputs hold the first two and write the next as cycle 2.
  Block a(borehole_block());
  a.start();
  const fs::path dir = temp_file("outputs");
  fs::remove_all(dir);
  fs::create_directories(dir);
  Writer w;
  std::string csv, passing;
  {
    Output fields(dir / "solid.h5");
    FragmentOutput pieces(dir);
    for (int k = 0; k < 3; ++k) {
      if (k == 2) {
        fields.save(w);
        pieces.save(w);
        csv = read_bytes(dir / "fragments.csv");
        passing = read_bytes(dir / "passing.csv");
      }
      a.run(5);
      fields.write(*a.m.solid, a.t);
      pieces.write(*a.m.solid, a.t);
    }
  }
  ASSERT_NE(read_bytes(dir / "fragments.csv"), csv) << "the third output wrote no rows";
  {
    Reader r("mem", w.bytes(), 0, w.bytes().size());
    Output fields(dir / "solid.h5", r);
    FragmentOutput pieces(dir, r);
    r.finish();
    EXPECT_EQ(fields.cycles(), 2u);
    EXPECT_EQ(read_bytes(dir / "fragments.csv"), csv);
    EXPECT_EQ(read_bytes(dir / "passing.csv"), passing);
    fields.write(*a.m.solid, a.t);
  }
  const std::vector<io::StepInfo> steps = io::H5File::open_read(dir / "solid.h5").steps();
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[2].cycle, 2u);
  // A state that counts more outputs than the file holds: the file is not the run's.
  Writer more;
  more.size("output.cycle", 7);
  Reader r("mem", more.bytes(), 0, more.bytes().size());
  try {
    Output fields(dir / "solid.h5", r);
    ADD_FAILURE() << "a solid.h5 with 3 steps was taken for a state of 7";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("solid.h5: holds no output step 3"), std::string::npos)
        << e.what();
  }
}

TEST(SolidRestart, RecordsAreCheckedByNameTypeCountAndRange) {
  Writer w;
  w.array<std::int32_t>("idx", std::vector<std::int32_t>{0, 5, 9});
  w.scalar("value", 1.5);
  const std::string bytes = w.bytes();
  auto reader = [&bytes] { return Reader("mem", bytes, 0, bytes.size()); };
  EXPECT_EQ(reader().indices("idx", 10), (std::vector<std::int32_t>{0, 5, 9}));
  auto refused = [](auto&& read, const std::string& what) {
    try {
      read();
      ADD_FAILURE() << "accepted; expected '" << what << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused([&] { reader().indices("idx", 9); }, "outside [0, 9)");
  refused([&] { reader().indices("other", 10); }, "found record 'idx'");
  refused([&] { reader().array<double>("idx", 3); }, "holds i32 values");
  refused([&] { reader().indices("idx", 10, 4); }, "the model needs 4");
  refused(
      [&] {
        Reader r = reader();
        r.indices("idx", 10);
        r.finish();
      },
      "follow the last record");
  refused(
      [&] {
        Reader r("mem", bytes, 0, bytes.size() - 3);
        r.indices("idx", 10);
        r.scalar<double>("value");
      },
      "truncated");
}

}  // namespace
}  // namespace blast::solid::restart
