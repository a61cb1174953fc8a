// Recording and replay figures (printed, never asserted: the machines are shared).
//   BM_ProcessFrame/recording:0|1  the processing thread's per-frame cost, FrameStage alone and
//                                  with the record copied into the recorder's ring (a writer
//                                  thread drains it, as in mwdd)
//   BM_EncodeBlock                 the writer's cost per frame: one second at 100 Hz into a zstd block
//   BM_Replay/<mode>               mwdctl replay's engine over a committed recording, frames/s, with
//                                  --output surveys: fixed and sweep-mean (target 1,000,000 frames/s)
//                                  and vector, where every sweep ends in a multi-station solve
//                                  (target 200,000 frames/s); every solve is made
#include <benchmark/benchmark.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/daemon_config.hpp"
#include "daemon/frame_stage.hpp"
#include "daemon/recorder.hpp"
#include "daemon/replay_runner.hpp"
#include "record/block_codec.hpp"
#include "record/recording_file.hpp"
#include "record/recording_header.hpp"

namespace {

using namespace mwd;

std::vector<record::Record> load(const std::string& name, record::RecordingHeader& header) {
  record::RecordingReader reader;
  std::string error;
  const std::string path = std::string(MWD_REGRESS_DIR) + "/recordings/" + name;
  if (!reader.open(path, error) || !record::header_from_json(reader.header_json(), header, error))
    throw std::runtime_error(error);
  std::vector<record::Record> records;
  while (reader.next(records) == record::RecordingReader::Step::block) {
  }
  return records;
}

std::vector<drivers::RawFrame> frames_of(const std::vector<record::Record>& records) {
  std::vector<drivers::RawFrame> out;
  for (const auto& r : records)
    if (r.kind == record::RecordKind::frame) out.push_back(r.frame);
  return out;
}

class NullSink final : public daemon::LineSink {
 public:
  void line(daemon::LineClass, std::int64_t, Format format, const void* ctx) noexcept override {
    char buf[daemon::OutputLine::kCapacity];
    benchmark::DoNotOptimize(format(ctx, buf, sizeof buf));
  }
};

void BM_ProcessFrame(benchmark::State& state) {
  record::RecordingHeader h;
  const auto frames = frames_of(load("sim-demo.mwdrec", h));
  const daemon::DaemonConfig config = daemon::load_config_string(h.config_toml, "recorded");
  daemon::FrameStage stage(config.pipeline.calibration, config.pipeline.processor);
  const bool recording = state.range(0) != 0;
  const std::string dir = std::filesystem::temp_directory_path() / "mwd-record-bench";
  std::filesystem::remove_all(dir);
  daemon::RecordConfig rc;
  rc.queue_records = 1 << 22;  // at millions of frames a second, more than a second of them
  rc.flush_interval_s = 0.2;
  daemon::Recorder recorder(rc, dir, {"bench", "", h.config_toml, "bench", ""});
  if (recording) recorder.start();
  NullSink sink;
  std::size_t i = 0;
  for (auto _ : state) {
    const drivers::RawFrame& f = frames[i++ % frames.size()];
    if (recording) recorder.push(record::Record::of_frame(f));
    benchmark::DoNotOptimize(stage.process(f, false, sink));
  }
  recorder.stop();
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(recording ? "recording on" : "recording off");
}
BENCHMARK(BM_ProcessFrame)->Arg(0)->Arg(1);

void BM_EncodeBlock(benchmark::State& state) {
  record::RecordingHeader h;
  const auto records = load("sim-demo.mwdrec", h);
  const std::vector<record::Record> block(records.begin(), records.begin() + 100);
  std::string out, error;
  std::size_t bytes = 0;
  for (auto _ : state) {
    out.clear();
    record::encode_block(block, 3, out, error);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(block.size()));
  state.counters["bytes_per_frame"] = static_cast<double>(bytes) / static_cast<double>(block.size());
  state.counters["MiB_per_day_100Hz"] =
      static_cast<double>(bytes) / static_cast<double>(block.size()) * 100 * 86400 / (1 << 20);
}
BENCHMARK(BM_EncodeBlock);

void replay(benchmark::State& state, const char* recording, const char* mode) {
  record::RecordingHeader h;
  const auto records = load(recording, h);
  std::string toml = h.config_toml;
  daemon::DaemonConfig config = daemon::load_config_string(toml, "recorded");
  if (mode) {
    const auto m = parse_reference_mode(mode);
    config.pipeline.processor.reference_mode = *m;
    if (*m != ReferenceMode::vector) config.pipeline.processor.vector_enabled = false;
  }
  std::uint64_t frames = 0, solves = 0;
  for (auto _ : state) {
    daemon::ReplayRunner runner(config, {}, {}, false, {nullptr, [](const StationSurvey&) {}});
    for (const auto& r : records) runner.feed(r);
    runner.finish();
    frames += runner.summary().frames;
    for (const auto& [k, v] : runner.summary().vectors) solves += v;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.counters["vector_solves_per_run"] = static_cast<double>(solves) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(replay, fixed, "sim-well.mwdrec", "fixed")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replay, sweep_mean, "sim-well.mwdrec", "sweep-mean")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replay, vector, "sim-well.mwdrec", nullptr)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
