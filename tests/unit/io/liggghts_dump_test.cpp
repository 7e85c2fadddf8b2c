#include "grancal/io/liggghts_dump.hpp"

#include <gtest/gtest.h>

#include "grancal/core/error.hpp"
#include "test_dir.hpp"

namespace grancal::io {
namespace {

// Two timesteps in the column order of in.sugar_drum's rotation dump, plus an extra column.
const char* const two_steps =
    "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-0.026 0.026\n-0.0135 0.0135\n-0.026 0.026\n"
    "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius c_extra\n"
    "5 1 0.001 0.002 -0.003 0.1 0.2 0.3 1 2 3 0.00053 42\n"
    "2 2 -1e-3 0 0 0 0 -0.5 0 0 0 0.0006 7\n"
    "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
    "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius c_extra\n"
    "5 1 0.004 0.005 0.006 0 0 0 0 0 0 0.00053 1\n";

TEST(LiggghtsDump, ReadsStepsColumnsAndTimes) {
  testing::TempDir dir("dump");
  const auto p = dir.write("d.dump", two_steps);
  const auto steps = read_liggghts_dump(p, 1e-5);
  ASSERT_EQ(steps.size(), 2u);
  const Snapshot& a = steps[0];
  EXPECT_NEAR(a.time, 0.01, 1e-15);  // 1000 steps * 1e-5 s
  EXPECT_EQ(a.id, (std::vector<std::int64_t>{5, 2}));
  EXPECT_EQ(a.type, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(a.radius[0], 0.00053);
  EXPECT_DOUBLE_EQ(a.radius[1], 0.0006);
  EXPECT_DOUBLE_EQ(a.position[0].z, -0.003);
  EXPECT_DOUBLE_EQ(a.velocity[0].y, 0.2);
  EXPECT_DOUBLE_EQ(a.velocity[1].z, -0.5);
  ASSERT_TRUE(a.has_omega());
  EXPECT_DOUBLE_EQ(a.omega[0].z, 3.0);
  EXPECT_FALSE(a.has_force());
  EXPECT_NEAR(steps[1].time, 0.02, 1e-15);
  EXPECT_EQ(steps[1].size(), 1u);
}

TEST(LiggghtsDump, AnyColumnOrderAndForces) {
  testing::TempDir dir("dump_order");
  const auto p = dir.write("d.dump",
                           "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                           "ITEM: ATOMS radius fz z fy y fx x id\n0.002 -3 0.3 -2 0.2 -1 0.1 11\n");
  const auto steps = read_liggghts_dump(p, 0.5);
  ASSERT_EQ(steps.size(), 1u);
  const Snapshot& s = steps[0];
  EXPECT_DOUBLE_EQ(s.time, 3.5);
  EXPECT_EQ(s.id[0], 11);
  EXPECT_EQ(s.type[0], 1);  // default when the column is absent
  EXPECT_EQ(s.position[0], (Vec3{0.1, 0.2, 0.3}));
  ASSERT_TRUE(s.has_force());
  EXPECT_EQ(s.force[0], (Vec3{-1, -2, -3}));
  EXPECT_EQ(s.velocity[0], (Vec3{0, 0, 0}));
}

TEST(LiggghtsDump, MissingColumnIsNamedWithFileAndLine) {
  testing::TempDir dir("dump_missing");
  const auto p = dir.write("d.dump",
                           "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                           "ITEM: ATOMS id type x y z vx vy vz\n1 1 0 0 0 0 0 0\n");
  try {
    read_liggghts_dump(p, 1e-5);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, p.string());
    EXPECT_EQ(e.where().line, 9);
    EXPECT_NE(std::string(e.what()).find("'radius'"), std::string::npos) << e.what();
  }
}

TEST(LiggghtsDump, TruncatedAndBadInputs) {
  testing::TempDir dir("dump_bad");
  const auto short_file = dir.write("a.dump",
                                    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                                    "ITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n");
  EXPECT_THROW(read_liggghts_dump(short_file, 1e-5), InputError);
  const auto bad_number = dir.write("b.dump",
                                    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                                    "ITEM: ATOMS id x y z radius\n1 0 zero 0 0.1\n");
  EXPECT_THROW(read_liggghts_dump(bad_number, 1e-5), InputError);
  const auto empty = dir.write("c.dump", "\n");
  EXPECT_THROW(read_liggghts_dump(empty, 1e-5), Error);
  EXPECT_THROW(read_liggghts_dump(dir.path() / "none.dump", 1e-5), Error);
  EXPECT_THROW(read_liggghts_dump(short_file, 0.0), ParameterError);
}

TEST(LiggghtsDump, SeveralFilesAreSortedByTime) {
  testing::TempDir dir("dump_many");
  const char* const head = "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n";
  const auto late = dir.write("late.dump", std::string("ITEM: TIMESTEP\n300\n") + head);
  const auto early = dir.write("early.dump", std::string("ITEM: TIMESTEP\n100\n") + head);
  const auto all = read_liggghts_dumps({late, early}, 1.0);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_DOUBLE_EQ(all[0].time, 100.0);
  EXPECT_DOUBLE_EQ(all[1].time, 300.0);
}

// A damaged count is refused before it sizes anything: NUMBER OF ATOMS of 10^18 in a file
// of a few lines reserved that many atoms (bad_alloc, "internal error", issue #16).
TEST(LiggghtsDump, ANumberOfAtomsTheFileCannotHoldIsRefused) {
  testing::TempDir dir("dump_huge");
  const auto p = dir.write("huge.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000000000\n"
                                        "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n");
  try {
    read_liggghts_dump(p, 1.0);
    ADD_FAILURE() << "a dump with 10^18 atoms in one line was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 9) << e.what();
    EXPECT_NE(std::string(e.what()).find("room for at most 1 atom lines"), std::string::npos) << e.what();
  }
}

TEST(LiggghtsDump, AnEmptyTimestepLineIsAnInputError) {
  testing::TempDir dir("dump_empty_step");
  const auto p = dir.write("empty.dump", "ITEM: TIMESTEP\n\nITEM: NUMBER OF ATOMS\n1\n");
  try {
    read_liggghts_dump(p, 1.0);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("timestep number"), std::string::npos) << e.what();
  }
}

TEST(LiggghtsDump, AFolderIsNamedAsAFolder) {
  testing::TempDir dir("dump_folder");
  try {
    read_liggghts_dump(dir.path(), 1.0);
    ADD_FAILURE() << "read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grancal::io
