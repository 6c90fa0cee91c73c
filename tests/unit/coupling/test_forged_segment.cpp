// A participant attaching to a forged or damaged segment refuses it with a message that
// names what is wrong, whatever field is out of range; it never reads outside the mapping.
#include "tests/unit/coupling/forged_segments.hpp"

#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <gtest/gtest.h>

#include <cstring>

namespace blast::coupling {
namespace {

namespace bip = boost::interprocess;

TEST(ForgedSegment, EveryFieldOutOfRangeIsRefusedWithAMessage) {
  const auto all = testing::forgeries();
  ASSERT_GE(all.size(), 30u);
  for (const auto& forgery : all) {
    Segment seg = Segment::create(testing::valid_layout());
    ASSERT_NO_THROW(Segment::attach(seg.name())) << "the valid segment itself";
    forgery.apply(seg);
    try {
      Segment::attach(seg.name());
      ADD_FAILURE() << "accepted a segment with " << forgery.what;
    } catch (const ProtocolError& e) {
      EXPECT_GT(std::strlen(e.what()), 20u) << forgery.what;
    }
  }
}

/// A shared-memory object of `bytes` bytes holding the first bytes of a valid segment.
std::string truncated_copy(std::size_t bytes) {
  Segment valid = Segment::create(testing::valid_layout());
  const std::string name = Segment::prefix() + "truncated-test";
  bip::shared_memory_object::remove(name.c_str());
  bip::shared_memory_object shm(bip::create_only, name.c_str(), bip::read_write);
  shm.truncate(static_cast<bip::offset_t>(bytes));
  if (bytes == 0) return name;  // nothing to map
  bip::mapped_region to(shm, bip::read_write);
  bip::shared_memory_object from_shm(bip::open_only, valid.name().c_str(), bip::read_only);
  bip::mapped_region from(from_shm, bip::read_only);
  std::memcpy(to.get_address(), from.get_address(), std::min(bytes, from.get_size()));
  return name;
}

TEST(ForgedSegment, TruncatedFilesAreRefused) {
  for (const std::size_t bytes : {std::size_t{0}, std::size_t{16}, sizeof(SegmentHeader) - 1,
                                  sizeof(SegmentHeader), sizeof(SegmentHeader) + 100}) {
    const std::string name = truncated_copy(bytes);
    EXPECT_THROW(Segment::attach(name), ProtocolError) << bytes << " bytes";
    bip::shared_memory_object::remove(name.c_str());
  }
}

}  // namespace
}  // namespace blast::coupling
