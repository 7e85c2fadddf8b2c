#include "grancal/io/snapshot.hpp"

#include <gtest/gtest.h>
#include <limits>

#include "grancal/core/error.hpp"

namespace grancal::io {
namespace {

Snapshot two_particles() {
  Snapshot s;
  s.id = {7, 9};
  s.type = {1, 2};
  s.position = {{0, 0, 0}, {1, 0, 0}};
  s.velocity = {{0, 0, 0}, {0, 1, 0}};
  s.radius = {0.5, 1.5};
  return s;
}

TEST(Snapshot, ValidSnapshotPassesAndReportsSize) {
  const Snapshot s = two_particles();
  EXPECT_NO_THROW(validate(s, "test"));
  EXPECT_EQ(s.size(), 2u);
  EXPECT_FALSE(s.has_omega());
  EXPECT_DOUBLE_EQ(mean_radius(s), 1.0);  // (0.5 + 1.5) / 2
}

TEST(Snapshot, SubsetKeepsEveryArrayInStep) {
  Snapshot s = two_particles();
  s.time = 0.25;
  s.omega = {{1, 0, 0}, {2, 0, 0}};  // force stays empty (unknown)
  const Snapshot second = subset(s, {0, 1});
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second.id, std::vector<std::int64_t>{9});
  EXPECT_EQ(second.type, std::vector<int>{2});
  EXPECT_DOUBLE_EQ(second.position[0].x, 1.0);
  EXPECT_DOUBLE_EQ(second.velocity[0].y, 1.0);
  EXPECT_DOUBLE_EQ(second.omega[0].x, 2.0);
  EXPECT_TRUE(second.force.empty());
  EXPECT_DOUBLE_EQ(second.radius[0], 1.5);
  EXPECT_DOUBLE_EQ(second.time, 0.25);
  EXPECT_NO_THROW(validate(second, "subset"));
  EXPECT_TRUE(subset(s, {0, 0}).empty());
  EXPECT_THROW(subset(s, {1}), Error);  // one flag per particle
}

TEST(Snapshot, MismatchedArrayIsNamed) {
  Snapshot s = two_particles();
  s.radius.pop_back();
  try {
    validate(s, "src");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}

TEST(Snapshot, NonPositiveOrNanValuesAreRejected) {
  Snapshot s = two_particles();
  s.radius[1] = 0.0;
  EXPECT_THROW(validate(s, "src"), Error);
  s = two_particles();
  s.velocity[0].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(s, "src"), Error);
  EXPECT_THROW(mean_radius(Snapshot{}), Error);
}

}  // namespace
}  // namespace grancal::io
