// A drum run's checkpoint.bin (drum/run.cpp), read as `grancal run --resume` reads it: case
// hash, run counters, engine state against the case's model, the outputs' series, the angle
// samples, checksum; against the tiny case. The seed is a real checkpoint: the tiny case
// run until its first VTK frame of the rotation, then stopped as by Ctrl-C.
#include <atomic>
#include <chrono>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "grancal/core/log.hpp"
#include "grancal/drum/run.hpp"
#include "seeds.hpp"
#include "tiny_drum.hpp"

namespace grancal::fuzz {
void fuzz_one(std::string_view input) {
  std::istringstream in{std::string(input)};
  drum::check_run_checkpoint(in, "checkpoint.bin", tiny_setup());
}

std::vector<std::string> fuzz_seeds() {
  const auto dir = std::filesystem::temp_directory_path() / ("grancal-fuzz-run-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  drum::RunOptions o;
  o.out_dir = dir;
  o.threads = 1;
  o.progress = false;
  o.checkpoint_every_s = 0.0;
  std::atomic<bool> done{false};
  std::thread stopper([&] {  // Ctrl-C once the rotation's first frame is written
    while (!done.load()) {
      if (std::filesystem::exists(dir / "vtk" / "particles_00000.vtp")) {
        drum::request_stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  const log::Level was = log::level();
  log::set_level(log::Level::error);
  const drum::RunResult r = drum::run_drum(tiny_setup(), o);
  log::set_level(was);
  done.store(true);
  stopper.join();
  if (!r.interrupted) throw std::runtime_error("fuzz_run_checkpoint: the seed run finished before it was stopped");
  std::vector<std::string> out = {read_bytes(dir / "checkpoint.bin")};
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace grancal::fuzz
