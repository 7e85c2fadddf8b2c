#include "grancal/campaign/job.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;

Job settle_job(const std::filesystem::path& out, int point, std::vector<double> params) {
  Job job;
  job.kind = JobKind::settle;
  job.point = point;
  job.params = std::move(params);
  job.dir = bed_dir(out, point);
  job.args = {"run", "case.toml", "--set", fmt::format("mu={}", job.params[0]), "--settle-only"};
  return job;
}

// What a fill child leaves: a settled bed in the working folder, then exit status 0.
void fill(const Job& job) {
  prepare_job(job);
  std::ofstream(working_dir(job) / "settled_bed.bin") << "bed";
  ASSERT_TRUE(finish_job(job, 0, 1.0).ok);
}

// A bed is reused only by the fill that made it: the same set's arguments. The set's number
// given to other parameters (a resumed sequential design) or a bed without its record (an older
// grancal's) is refused, with the reason.
TEST(BedRecord, ABedIsReusedOnlyForTheArgumentsThatFilledIt) {
  ScratchDir dir("bed-record");
  const Job first = settle_job(dir.path(), 2, {0.25});
  fill(first);
  EXPECT_TRUE(std::filesystem::exists(bed_file(dir.path(), 2)));
  EXPECT_FALSE(std::filesystem::exists(working_dir(first))) << "the fill's folder is moved into place";
  EXPECT_EQ(bed_mismatch(first), "");

  const Job other = settle_job(dir.path(), 2, {0.75});
  const std::string why = bed_mismatch(other);
  EXPECT_NE(why.find("other settings"), std::string::npos) << why;
  EXPECT_NE(why.find("mu=0.25"), std::string::npos) << why;
  EXPECT_NE(why.find("mu=0.75"), std::string::npos) << why;

  std::filesystem::remove(bed_dir(dir.path(), 2) / "fill.json");
  EXPECT_NE(bed_mismatch(first).find("older grancal"), std::string::npos);

  std::ofstream(bed_dir(dir.path(), 2) / "fill.json") << "{\"args\": [";
  EXPECT_NE(bed_mismatch(first).find("unreadable"), std::string::npos);
}

}  // namespace
}  // namespace grancal::campaign
