// TensorBoard event files: the checksum against CRC-32C's published check value, rsl_rl's tags,
// and a real training run read back by an independent reader (tests/support/read_tfevents.py:
// protoc's Python classes, its own framing and CRC-32C checks).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dppo/runner/tensorboard_writer.h"
#include "dppo/util/json.h"
#include "support/cli_run.h"

namespace dppo {
namespace {

namespace fs = std::filesystem;

uint32_t mask(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + 0xa282ead8u; }

TEST(TensorBoard, MaskedCrcIsTfRecordsOverCrc32c) {
  EXPECT_EQ(masked_crc32c("123456789"), mask(0xE3069283u));  // CRC-32C's check value
  EXPECT_EQ(masked_crc32c(""), mask(0u));
  EXPECT_EQ(masked_crc32c(std::string(32, '\0')), mask(0x8A9136AAu));  // RFC 3720 B.4
}

TEST(TensorBoard, TagsFollowRslRl) {
  EXPECT_EQ(tensorboard_tag("mean_return"), "Train/mean_reward");
  EXPECT_EQ(tensorboard_tag("value_loss"), "Loss/value_function");
  EXPECT_EQ(tensorboard_tag("action_std"), "Policy/mean_noise_std");
  EXPECT_EQ(tensorboard_tag("steps_per_s"), "Perf/total_fps");
  EXPECT_EQ(tensorboard_tag("episode/rew_tracking_lin_vel"), "Episode/rew_tracking_lin_vel");
  EXPECT_EQ(tensorboard_tag("clip_fraction"), "Loss/clip_fraction");
  EXPECT_EQ(tensorboard_tag("something_new"), "Train/something_new");
}

// (tag, step) -> value of every scalar the reader found; fails the test if it cannot read them
// or finds an iteration's scalar twice
std::map<std::pair<std::string, int64_t>, double> read_events(const fs::path& dir, int* files) {
  const auto r =
      testing::run_shell("/usr/bin/python3 " DPPO_SOURCE_DIR "/tests/support/read_tfevents.py " +
                         dir.string() + " 2>/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::map<std::pair<std::string, int64_t>, double> values;
  std::set<std::string> names;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    const Json e = Json::parse(line);
    const std::string tag = e["tag"];
    const bool first = values.emplace(std::make_pair(tag, e["step"]), e["value"]).second;
    // (time-indexed tags step in whole seconds: iterations shorter than that share a step)
    EXPECT_TRUE(first || tag.ends_with("/time")) << tag << " at step " << e["step"] << " twice";
    names.insert(e["file"].get<std::string>());
  }
  *files = static_cast<int>(names.size());
  return values;
}

TEST(TensorBoard, AnIndependentReaderReadsBackEveryScalarOfATrainingRun) {
  const fs::path dir = fs::temp_directory_path() / "dppo_tensorboard_run";
  fs::remove_all(dir);
  auto r = testing::run_cli("train " + testing::kTiny + "--set runner.iterations=3 --out " +
                            dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::copy_file(dir / "latest.pt", dir.parent_path() / "dppo_tensorboard_it3.pt",
                fs::copy_options::overwrite_existing);
  r = testing::run_cli("train --resume --set runner.iterations=5 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // as a kill leaves a run: iterations 4 and 5 logged but not checkpointed, a torn last record
  fs::copy_file(dir.parent_path() / "dppo_tensorboard_it3.pt", dir / "latest.pt",
                fs::copy_options::overwrite_existing);
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("events.out.tfevents.", 0) != 0) continue;
    std::ofstream(entry.path(), std::ios::app | std::ios::binary) << "\x20\x00\x00";
  }
  r = testing::run_cli("train --resume --set runner.iterations=5 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;

  int files = 0;
  const auto events = read_events(dir, &files);
  EXPECT_EQ(files, 3) << "each session adds an event file";
  std::ifstream metrics(dir / "metrics.jsonl");
  int rows = 0, checked = 0;
  for (std::string line; std::getline(metrics, line); ++rows) {
    const Json row = Json::parse(line);
    const int64_t step = row["iteration"];
    for (const auto& [key, value] : row.items()) {
      if (value.is_null()) continue;  // no finished episode: not written
      const auto it = events.find({tensorboard_tag(key), step});
      ASSERT_NE(it, events.end()) << key << " at iteration " << step;
      EXPECT_EQ(it->second, static_cast<float>(value.get<double>())) << key;
      ++checked;
    }
  }
  EXPECT_EQ(rows, 5);
  EXPECT_GT(checked, 5 * 10);

  // the reader's checks are real: one flipped byte in an event file is found
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("events.out.tfevents.", 0) != 0) continue;
    std::fstream f(entry.path(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x7f');
  }
  const auto damaged = testing::run_shell(
      "/usr/bin/python3 " DPPO_SOURCE_DIR "/tests/support/read_tfevents.py " + dir.string());
  EXPECT_NE(damaged.exit_code, 0);
  EXPECT_NE(damaged.output.find("checksum mismatch"), std::string::npos) << damaged.output;
}

}  // namespace
}  // namespace dppo
