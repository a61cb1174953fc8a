// Prints the CAN link's throughput figures: what the driver sustained on
// vcan against mwd-sim beside what candump received of the same traffic
// (and of a cangen flood) in the same guest, and the theoretical maxima of
// classic CAN at 500 kbit/s and 1 Mbit/s. Measurements come in as
// arguments from run_can_bench.sh; the maxima are computed here.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/can/can_bus_budget.hpp"

int main(int argc, char** argv) {
  double driver_frames = 0, candump_samples = 0, seconds = 0, flood_frames = 0, flood_seconds = 0;
  double syncs = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double v = std::strtod(argv[i + 1], nullptr);
    if (a == "--driver-frames")
      driver_frames = v;
    else if (a == "--syncs")
      syncs = v;
    else if (a == "--candump-samples")
      candump_samples = v;
    else if (a == "--seconds")
      seconds = v;
    else if (a == "--flood-frames")
      flood_frames = v;
    else if (a == "--flood-seconds")
      flood_seconds = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  using namespace mwd::bench;
  std::printf("classic CAN, one sample = SYNC + 2 x 7-byte TPDO, worst-case stuffing: %d bits\n", sample_bits_worst());
  std::printf("  SYNC %d bits, TPDO %d bits\n", classic_frame_bits_worst(0), classic_frame_bits_worst(7));
  std::printf("  theoretical maximum at  500 kbit/s: %7.0f samples/s\n", max_samples_per_s(500e3));
  std::printf("  theoretical maximum at 1000 kbit/s: %7.0f samples/s\n", max_samples_per_s(1e6));
  std::printf("with the temperature channel (can.temperature, 2 x 8-byte TPDO): %d bits\n", sample_bits_worst(8));
  std::printf("  theoretical maximum at  500 kbit/s: %7.0f samples/s\n", max_samples_per_s(500e3, 8));
  std::printf("  theoretical maximum at 1000 kbit/s: %7.0f samples/s\n", max_samples_per_s(1e6, 8));
  if (seconds > 0) {
    const double d = driver_frames / seconds, c = candump_samples / seconds;
    std::printf("measured on vcan (User-Mode Linux guest; only the ratios mean anything):\n");
    std::printf("  SYNCs sent by the driver:            %8.0f /s\n", syncs / seconds);
    std::printf("  samples delivered by the driver:     %8.0f /s (%.0f frames/s on the bus incl. SYNC)\n", d, 3 * d);
    std::printf("  same traffic seen by candump:        %8.0f samples/s\n", c);
    if (c > 0) std::printf("  driver / candump:                    %8.2f\n", d / c);
  }
  if (flood_seconds > 0) {
    std::printf("  cangen flood received by candump:    %8.0f frames/s (= %.0f samples/s at 3 frames each)\n",
                flood_frames / flood_seconds, flood_frames / flood_seconds / 3);
  }
  return 0;
}
