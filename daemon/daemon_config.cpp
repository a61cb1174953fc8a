#include "daemon/daemon_config.hpp"

#include "geo/site_input.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/angles.hpp"
#include "daemon/base/calibration_file.hpp"
#include "daemon/base/config_reader.hpp"
#include "daemon/base/log_level_config.hpp"
#include "daemon/base/small_file.hpp"
#include "record/recording_file.hpp"
#include "record/recording_header.hpp"

namespace mwd::daemon {

namespace {

// Runs a library validate() and turns its std::invalid_argument into a
// ConfigError that names the file (the message already names the key).
template <typename F>
void validated(const ConfigReader& r, std::string_view table, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(r.name() + ": [" + std::string(table) + "]: " + e.what());
  }
}

[[noreturn]] void fail_from_field(const ConfigReader& r, const FieldSetup& field, FieldValue v, const char* what,
                                  const ConfigProblem& p) {
  r.fail("field", field_key_of(field, v), std::string("the ") + what + " it gives " + describe(p));
}

// What core found wrong with the processing settings, said as the reader
// says it: file, line, key and reason. The relations between settings
// (order and sectors, the vector mode's needs) are core's rules; their
// wording for the file is here.
[[noreturn]] void fail_processing(const ConfigReader& r, const FieldSetup& field, const ConfigProblem& p) {
  const auto whole = [](double v) { return std::to_string(static_cast<long long>(v)); };
  switch (p.bound) {
    case Bound::enough_sectors:
      r.fail("fit", "order",
             "order " + whole(p.value) + " needs at least " + whole(p.lo) + " sectors (2N+1), but sweep.sectors is " +
                 whole(p.hi));
    case Bound::needs_reference_field:
      r.fail("reference", "mode",
             "\"vector\" needs a reference field: give [field] latitude_deg and longitude_deg (WMM2025), "
             "or total_nt and dip_deg");
    case Bound::needs_vector_model: r.fail("vector", "enabled", "reference.mode = \"vector\" needs the vector model");
    default: break;
  }
  // The reference field, and [north] values that [north] does not give, come from [field].
  switch (p.setting) {
    case Setting::reference_field_total: fail_from_field(r, field, FieldValue::total, "total field", p);
    case Setting::reference_field_dip_deg: fail_from_field(r, field, FieldValue::dip, "dip", p);
    case Setting::north_declination_deg:
      if (!r.has("north", "declination_deg")) fail_from_field(r, field, FieldValue::declination, "declination", p);
      break;
    case Setting::north_grid_convergence_deg:
      if (!r.has("north", "grid_convergence_deg"))
        fail_from_field(r, field, FieldValue::grid_convergence, "grid convergence", p);
      break;
    default: break;
  }
  if (const auto key = config_key_of(p.setting)) r.fail(key->table, key->key, describe(p));
  throw ConfigError(r.name() + ": [processing]: " + to_string(p));
}

std::uint32_t can_id(ConfigReader& r, std::string_view key, std::uint32_t fallback) {
  return static_cast<std::uint32_t>(r.integer("can", key, fallback, 0, 0x7FF));
}

void read_can(ConfigReader& r, drivers::can::CanLinkConfig& c) {
  c.interface = r.string("can", "interface", c.interface);
  c.node_id = static_cast<int>(r.integer("can", "node_id", c.node_id, 1, 127));
  c.sync_id = can_id(r, "sync_id", c.sync_id);
  c.nmt_id = can_id(r, "nmt_id", c.nmt_id);
  for (auto [key, field] : {std::pair{"tpdo1_id", &c.tpdo1_id}, std::pair{"tpdo2_id", &c.tpdo2_id},
                            std::pair{"heartbeat_id", &c.heartbeat_id}, std::pair{"emcy_id", &c.emcy_id}}) {
    double v = 0;
    if (r.optional_number("can", key, 0, 0x7FF, v)) {
      if (v != std::floor(v)) r.fail("can", key, "must be a whole number");
      *field = static_cast<std::uint32_t>(v);
    }
  }
  c.poll_rate_hz = r.number("can", "poll_rate_hz", c.poll_rate_hz, 0.1, 10000.0);
  c.pair_timeout_ms = static_cast<int>(r.integer("can", "pair_timeout_ms", c.pair_timeout_ms, 1, 10000));
  c.heartbeat_timeout_ms =
      static_cast<int>(r.integer("can", "heartbeat_timeout_ms", c.heartbeat_timeout_ms, 10, 600000));
  c.send_nmt_start = r.boolean("can", "send_nmt_start", c.send_nmt_start);
  c.fd = r.boolean("can", "fd", c.fd);
  c.temperature = r.boolean("can", "temperature", c.temperature);
  c.bus_error_frames = r.boolean("can", "bus_error_frames", c.bus_error_frames);
  c.g_scale = r.number("can", "g_scale", c.g_scale, 1e-6, 1e6);
  c.h_scale = r.number("can", "h_scale", c.h_scale, 1e-6, 1e6);
  validated(r, "can", [&] { c.validate(); });
}

void read_rtu(ConfigReader& r, drivers::rtu::RtuLinkConfig& c) {
  c.device = r.string("rtu", "device", c.device);
  c.serial.baud = static_cast<int>(r.integer("rtu", "baud", c.serial.baud, 300, 4000000));
  const std::string parity = r.string("rtu", "parity", std::string(1, c.serial.parity));
  if (parity != "N" && parity != "E" && parity != "O") r.fail("rtu", "parity", "must be \"N\", \"E\" or \"O\"");
  c.serial.parity = parity[0];
  c.serial.data_bits = static_cast<int>(r.integer("rtu", "data_bits", c.serial.data_bits, 7, 8));
  c.serial.stop_bits = static_cast<int>(r.integer("rtu", "stop_bits", c.serial.stop_bits, 1, 2));
  c.slave_id = static_cast<int>(r.integer("rtu", "slave_id", c.slave_id, 1, 247));
  const auto fc = r.integer("rtu", "function", static_cast<int>(c.function), 3, 4);
  c.function = fc == 3 ? drivers::rtu::ReadFunction::holding_registers : drivers::rtu::ReadFunction::input_registers;
  c.register_address = static_cast<int>(r.integer("rtu", "register_address", c.register_address, 0, 65535));
  c.register_count = static_cast<int>(r.integer("rtu", "register_count", c.register_count, 6, 9));
  c.poll_rate_hz = r.number("rtu", "poll_rate_hz", c.poll_rate_hz, 0.0, 10000.0);
  c.response_timeout_ms = static_cast<int>(r.integer("rtu", "response_timeout_ms", c.response_timeout_ms, 1, 10000));
  c.byte_timeout_ms = static_cast<int>(r.integer("rtu", "byte_timeout_ms", c.byte_timeout_ms, 1, 10000));
  c.pipeline = r.boolean("rtu", "pipeline", c.pipeline);
  c.rs485 = r.boolean("rtu", "rs485", c.rs485);
  c.offline_after_timeouts =
      static_cast<int>(r.integer("rtu", "offline_after_timeouts", c.offline_after_timeouts, 1, 1000));
  c.reconnect_min_ms = static_cast<int>(r.integer("rtu", "reconnect_min_ms", c.reconnect_min_ms, 10, 60000));
  c.reconnect_max_ms = static_cast<int>(r.integer("rtu", "reconnect_max_ms", c.reconnect_max_ms, 10, 600000));
  validated(r, "rtu", [&] { c.validate(); });
}

void read_sim(ConfigReader& r, drivers::SimulatedLinkConfig& c) {
  const std::string scenario = r.string("sim", "scenario", "demo");
  try {
    c.model = sim::scenario(scenario);
  } catch (const std::invalid_argument& e) {
    r.fail("sim", "scenario", e.what());
  }
  c.rate_hz = r.number("sim", "rate_hz", c.rate_hz, 0.1, 1e7);
  c.model.rpm = r.number("sim", "rpm", c.model.rpm, 0.0, 600.0);
  c.model.seed = static_cast<std::uint32_t>(r.integer("sim", "seed", c.model.seed, 0, 2147483647));
  // The tool's temperature and its sensors' own errors (docs/calibration.md).
  c.temperature = r.boolean("sim", "temperature", c.temperature);
  sim::SimTemperature& t = c.model.temperature;
  t.start_c = r.number("sim", "temperature_start_c", t.start_c, -60.0, 250.0);
  t.ramp_c_per_min = r.number("sim", "temperature_ramp_c_per_min", t.ramp_c_per_min, -100.0, 100.0);
  // Without an end, a ramp runs to the end of the range it heads for.
  const double open_end = t.ramp_c_per_min > 0.0 ? 250.0 : t.ramp_c_per_min < 0.0 ? -60.0 : t.start_c;
  t.end_c = r.number("sim", "temperature_end_c", open_end, -60.0, 250.0);
  const std::string errors = r.string("sim", "sensor_errors", "none");
  try {
    sim::apply_sensor_errors(errors, c.model);
  } catch (const std::invalid_argument& e) {
    r.fail("sim", "sensor_errors", e.what());
  }
  validated(r, "sim", [&] { c.validate(); });
}

void read_replay(ConfigReader& r, drivers::ReplayLinkConfig& c) {
  if (auto files = r.string_list("replay", "recordings")) c.files = std::move(*files);
  c.speed = r.number("replay", "speed", c.speed, 0.01, 1000.0);
  c.loop = r.boolean("replay", "loop", c.loop);
  validated(r, "replay", [&] { c.validate(); });
}

// [replay] processing = "recorded": the calibration and every processing
// setting come from the first recording's header, so the replay computes
// what the rig computed; the file may then not give them itself.
void apply_recorded_processing(ConfigReader& r, DaemonConfig& c) {
  for (const char* table : {"calibration", "survey", "sweep", "fit", "reference", "field", "vector", "qc",
                            "station_survey", "station", "north"})
    if (r.has_table(table))
      r.fail("replay", "processing",
             std::string("is \"recorded\" (the default), so [") + table +
                 "] comes from the recording and may not be given here; set processing = \"configured\" to use this "
                 "file's settings instead");
  std::vector<std::string> files;
  try {
    files = drivers::expand_recordings(c.replay.files);
  } catch (const std::invalid_argument& e) {
    r.fail("replay", "recordings", e.what());
  }
  record::RecordingReader reader;
  record::RecordingHeader header;
  std::string error;
  if (!reader.open(files.front(), error) || !record::header_from_json(reader.header_json(), header, error))
    r.fail("replay", "recordings", error);
  const DaemonConfig recorded = load_config_string(header.config_toml, files.front() + " (recorded configuration)",
                                                   std::nullopt, header.calibration ? &*header.calibration : nullptr);
  c.pipeline.calibration = recorded.pipeline.calibration;
  c.calibration_file_text = recorded.calibration_file_text;
  c.pipeline.processor = recorded.pipeline.processor;
  c.field = recorded.field;
  c.replay_start_fit_state = header.fit_state;
}

// A replay must never pass for live data: its own state directory (so the
// real survey log and fit are untouched), and nothing that leaves the unit
// as if it were measured now (recording, WITS to the rig's recorder).
void apply_replay_rules(ConfigReader& r, DaemonConfig& c, bool state_given) {
  if (!state_given) c.state_directory = kReplayStateDirectory;
  std::error_code ec;
  const auto canonical = [&](const std::string& p) {
    return std::filesystem::weakly_canonical(p, ec).lexically_normal();
  };
  if (canonical(c.state_directory) == canonical(kLiveStateDirectory) ||
      std::filesystem::equivalent(c.state_directory, kLiveStateDirectory, ec))
    r.fail("state", "directory",
           "a replay must not use the live state directory " + std::string(kLiveStateDirectory) +
               " (it would write the real survey log): leave it out for " + kReplayStateDirectory);
  if (c.record.enabled && r.has("record", "enabled"))
    r.fail("record", "enabled", "a replay is not recorded again: remove it or set it to false");
  c.record.enabled = false;
  if (c.wits.enabled)
    r.fail("wits", "enabled", "WITS is off in a replay: the rig's recorder would take it for live data");
  c.plc.map.replay = true;
  c.pipeline.replay = true;
}

AxisCalibration read_axis(ConfigReader& r, const char* prefix) {
  AxisCalibration a;
  const auto off = r.vector3("calibration", std::string(prefix) + "_offset", {0, 0, 0});
  const auto sc = r.vector3("calibration", std::string(prefix) + "_scale", {1, 1, 1});
  for (int i = 0; i < 3; ++i) {
    if (sc[static_cast<std::size_t>(i)] == 0.0)
      r.fail("calibration", std::string(prefix) + "_scale", "scale factors must not be zero");
    a.offset[i] = off[static_cast<std::size_t>(i)];
    a.scale[i] = sc[static_cast<std::size_t>(i)];
  }
  return a;
}

// [calibration] file: a tool's calibration file (docs/calibration.md). Its K
// maps counts straight into the tool frame, so the inline per-axis keys and
// the axis map may not be given with it. recorded_text: the file's bytes as
// a recording kept them, read instead of the file.
void read_calibration(ConfigReader& r, DaemonConfig& c, const std::string* recorded_text) {
  if (!r.has("calibration", "file")) {
    SensorCalibration inline_keys;
    inline_keys.accelerometer = read_axis(r, "accelerometer");
    inline_keys.magnetometer = read_axis(r, "magnetometer");
    const auto axes = r.strings3("calibration", "axes", {"+x", "+y", "+z"});
    try {
      inline_keys.axes = AxisMap::parse({axes[0], axes[1], axes[2]});
    } catch (const std::invalid_argument& e) {
      r.fail("calibration", "axes", e.what());
    }
    c.pipeline.calibration = order_zero_calibration(inline_keys);
    return;
  }
  for (const char* key :
       {"accelerometer_offset", "accelerometer_scale", "magnetometer_offset", "magnetometer_scale", "axes"})
    if (r.has("calibration", key))
      r.fail("calibration", key,
             "may not be given with [calibration] file: the file's matrices map counts straight into the tool frame "
             "(docs/calibration.md); remove it");
  const std::string path = r.string("calibration", "file", "");
  if (!std::filesystem::path(path).is_absolute())
    r.fail("calibration", "file", "must be an absolute path, such as /etc/mwdd/tool-calibration.cal");
  std::string text;
  if (recorded_text) {
    text = *recorded_text;
  } else {
    SmallFileOptions options;
    options.max_bytes = 256 * 1024;  // a calibration file is a few kilobytes
    options.regular_only = true;
    SmallFile file = read_small_file(path, options);
    if (!file.ok()) r.fail("calibration", "file", file.error);
    text = std::move(file.bytes);
  }
  try {
    c.pipeline.calibration = parse_calibration(text, path);
  } catch (const ConfigError& e) {
    r.fail("calibration", "file", std::string("is refused: ") + e.what());
  }
  c.calibration_file_text = std::move(text);
}

DaemonConfig read(ConfigReader& r, std::optional<double> today_decimal_year, const std::string* recorded_calibration) {
  DaemonConfig c;
  c.source = r.name();

  const std::string kind = r.string("link", "kind", "sim");
  if (kind == "can")
    c.link = LinkKind::can;
  else if (kind == "rtu")
    c.link = LinkKind::rtu;
  else if (kind == "sim")
    c.link = LinkKind::sim;
  else if (kind == "replay")
    c.link = LinkKind::replay;
  else
    r.fail("link", "kind", "must be \"can\", \"rtu\", \"sim\" or \"replay\", got \"" + kind + "\"");
  // Every link table present is validated, so a typo in an unused one is still caught.
  if (c.link == LinkKind::can || r.has_table("can")) read_can(r, c.can);
  if (c.link == LinkKind::rtu || r.has_table("rtu")) read_rtu(r, c.rtu);
  if (c.link == LinkKind::sim || r.has_table("sim")) read_sim(r, c.sim);
  bool recorded_processing = false;
  if (c.link == LinkKind::replay || r.has_table("replay")) {
    read_replay(r, c.replay);
    const std::string processing = r.string("replay", "processing", "recorded");
    if (processing != "recorded" && processing != "configured")
      r.fail("replay", "processing", "must be \"recorded\" or \"configured\", got \"" + processing + "\"");
    recorded_processing = c.link == LinkKind::replay && processing == "recorded";
  }

  read_calibration(r, c, recorded_calibration);

  ProcessorConfig& p = c.pipeline.processor;
  p.survey.azimuth_min_inclination_deg =
      r.number("survey", "azimuth_min_inclination_deg", p.survey.azimuth_min_inclination_deg, 0.0, 45.0);
  p.survey.gravity_toolface_min_inclination_deg = r.number("survey", "gravity_toolface_min_inclination_deg",
                                                           p.survey.gravity_toolface_min_inclination_deg, 0.0, 45.0);

  p.sweep.sectors = static_cast<int>(r.integer("sweep", "sectors", p.sweep.sectors, 3, kMaxSectors));
  p.sweep.min_samples_per_sector = static_cast<std::uint32_t>(
      r.integer("sweep", "min_samples_per_sector", p.sweep.min_samples_per_sector, 1, 100000));
  p.sweep.inclination_tolerance_deg =
      r.number("sweep", "inclination_tolerance_deg", p.sweep.inclination_tolerance_deg, 0.01, 30.0);
  p.sweep.gravity_tolerance = r.number("sweep", "gravity_tolerance", p.sweep.gravity_tolerance, 0.0001, 0.5);
  p.sweep.max_duration_s = r.number("sweep", "max_duration_s", p.sweep.max_duration_s, 0.1, 86400.0);

  p.sweep.order = static_cast<int>(r.integer("fit", "order", p.sweep.order, kMinTrigOrder, kMaxTrigOrder));
  p.fit_limits.max_condition = r.number("fit", "max_condition", p.fit_limits.max_condition, 1.0, 1e12);
  p.max_fit_residual_rms_deg = r.number("fit", "max_residual_rms_deg", p.max_fit_residual_rms_deg, 0.001, 90.0);

  // The reference field decides the default mode: with one, the vector model
  // gives every sweep its station azimuth (the recommended setting).
  c.field = read_field_config(r, today_decimal_year ? *today_decimal_year : geo::current_decimal_year());
  if (c.field.configured) p.reference_field = c.field.earth_field();
  const std::string mode = r.string("reference", "mode", c.field.configured ? "vector" : "fixed");
  const auto m = parse_reference_mode(mode);
  if (!m) r.fail("reference", "mode", "must be \"fixed\", \"sweep-mean\" or \"vector\", got \"" + mode + "\"");
  p.reference_mode = *m;
  p.vector_enabled = r.boolean("vector", "enabled", p.vector_enabled);
  VectorTrackerConfig& vc = p.vector;
  vc.max_stations = static_cast<int>(r.integer("vector", "max_stations", vc.max_stations, 1, 20));
  vc.frames_per_sector = static_cast<int>(r.integer("vector", "frames_per_sector", vc.frames_per_sector, 1, 4096));
  vc.limits.max_bias_sigma_nt = r.number("vector", "max_bias_sigma_nt", vc.limits.max_bias_sigma_nt, 0.1, 100000.0);
  vc.limits.max_azimuth_sigma_deg =
      r.number("vector", "max_azimuth_sigma_deg", vc.limits.max_azimuth_sigma_deg, 0.001, 45.0);
  vc.same_station_inclination_deg =
      r.number("vector", "same_station_inclination_deg", vc.same_station_inclination_deg, 0.01, 20.0);
  vc.same_station_azimuth_deg = r.number("vector", "same_station_azimuth_deg", vc.same_station_azimuth_deg, 0.01, 90.0);
  p.qc.gravity_tolerance_g = r.number("qc", "gravity_tolerance_g", p.qc.gravity_tolerance_g, 0.0001, 0.4);
  p.qc.field_tolerance_nt = r.number("qc", "field_tolerance_nt", p.qc.field_tolerance_nt, 1.0, 50000.0);
  p.qc.dip_tolerance_deg = r.number("qc", "dip_tolerance_deg", p.qc.dip_tolerance_deg, 0.001, 45.0);
  p.station_surveys = r.boolean("station_survey", "enabled", p.station_surveys);
  StillConfig& still = p.still;
  still.still_time_s = r.number("station_survey", "still_time_s", still.still_time_s, 0.5, 3600.0);
  still.max_toolface_change_deg =
      r.number("station_survey", "max_toolface_change_deg", still.max_toolface_change_deg, 0.1, 90.0);
  still.gravity_tolerance_g = r.number("station_survey", "gravity_tolerance_g", still.gravity_tolerance_g, 0.0001, 0.1);
  still.max_gravity_axis_change_g =
      r.number("station_survey", "max_gravity_axis_change_g", still.max_gravity_axis_change_g, 0.0001, 0.1);
  still.command_window_s = r.number("station_survey", "command_window_s", still.command_window_s, 0.01, 10.0);
  double az = 0;
  if (r.optional_number("reference", "azimuth_deg", -360.0, 720.0, az)) p.reference_azimuth_deg = wrap_360(az);

  p.station.inclination_deg = r.number("station", "inclination_tolerance_deg", p.station.inclination_deg, 0.01, 90.0);
  p.station.azimuth_deg = r.number("station", "azimuth_tolerance_deg", p.station.azimuth_deg, 0.01, 180.0);
  p.station.hysteresis = r.number("station", "hysteresis", p.station.hysteresis, 0.01, 0.99);
  p.station.window_frames =
      static_cast<std::uint32_t>(r.integer("station", "window_frames", p.station.window_frames, 1, 100000));

  // [north] values, when given, override what [field] derives (the model's
  // declination, the UTM zone's convergence).
  double north_value = 0.0;
  if (r.optional_number("north", "declination_deg", -180.0, 180.0, north_value))
    p.north.declination_deg = north_value;
  else if (c.field.uses_model || c.field.reference.declination_source == FieldValueSource::configured)
    p.north.declination_deg = c.field.reference.declination_deg;
  if (r.optional_number("north", "grid_convergence_deg", -10.0, 10.0, north_value))
    p.north.grid_convergence_deg = north_value;
  else if (c.field.grid_convergence_deg)
    p.north.grid_convergence_deg = *c.field.grid_convergence_deg;

  c.display.path = r.string("display", "socket", c.display.path);
  if (c.display.path.empty() || c.display.path.front() != '/') r.fail("display", "socket", "must be an absolute path");
  const std::string mode_text = r.string("display", "mode", "0660");
  try {
    std::size_t used = 0;
    const unsigned long v = std::stoul(mode_text, &used, 8);
    if (used != mode_text.size() || v > 0777) throw std::invalid_argument("");
    c.display.mode = static_cast<mode_t>(v);
  } catch (...) {
    r.fail("display", "mode", "must be an octal permission string such as \"0660\"");
  }
  c.display.group = r.string("display", "group", c.display.group);
  c.display.client_buffer_bytes = static_cast<std::size_t>(r.integer(
      "display", "client_buffer_bytes", static_cast<std::int64_t>(c.display.client_buffer_bytes), 4096, 1 << 30));
  c.display.max_clients = static_cast<std::size_t>(
      r.integer("display", "max_clients", static_cast<std::int64_t>(c.display.max_clients), 1, 4096));
  c.status_interval_s = r.number("display", "status_interval_s", c.status_interval_s, 0.1, 60.0);

  const bool state_given = r.has("state", "directory");
  c.state_directory = r.string("state", "directory", c.state_directory);
  if (c.state_directory.empty()) r.fail("state", "directory", "must not be empty");
  c.state.min_interval_s = r.number("state", "min_interval_s", c.state.min_interval_s, 0.0, 86400.0);
  c.state.max_interval_s = r.number("state", "max_interval_s", c.state.max_interval_s, 0.0, 86400.0 * 7);
  if (c.state.max_interval_s < c.state.min_interval_s)
    r.fail("state", "max_interval_s", "must not be shorter than state.min_interval_s");
  c.state.material_change_deg = r.number("state", "material_change_deg", c.state.material_change_deg, 0.0, 90.0);

  c.pipeline.ring_frames = static_cast<std::size_t>(
      r.integer("pipeline", "ring_frames", static_cast<std::int64_t>(c.pipeline.ring_frames), 16, 1 << 24));
  c.pipeline.output_lines = static_cast<std::size_t>(
      r.integer("pipeline", "output_lines", static_cast<std::int64_t>(c.pipeline.output_lines), 16, 1 << 22));

  read_wits_config(r, c.wits);
  plc::read_plc_config(r, c.plc);

  c.log_level = read_log_level(r);

  read_record_config(r, c.record);
  if (c.link == LinkKind::replay) apply_replay_rules(r, c, state_given);
  if (recorded_processing) apply_recorded_processing(r, c);

  r.finish();
  if (const auto problem = p.check()) fail_processing(r, c.field, *problem);
  c.resolved_toml = r.resolved_toml();
  return c;
}

}  // namespace

std::optional<ConfigKey> config_key_of(Setting s) noexcept {
  switch (s) {
    case Setting::survey_azimuth_min_inclination_deg: return ConfigKey{"survey", "azimuth_min_inclination_deg"};
    case Setting::survey_gravity_toolface_min_inclination_deg:
      return ConfigKey{"survey", "gravity_toolface_min_inclination_deg"};
    case Setting::sweep_sectors: return ConfigKey{"sweep", "sectors"};
    case Setting::sweep_order: return ConfigKey{"fit", "order"};
    case Setting::sweep_min_samples_per_sector: return ConfigKey{"sweep", "min_samples_per_sector"};
    case Setting::sweep_inclination_tolerance_deg: return ConfigKey{"sweep", "inclination_tolerance_deg"};
    case Setting::sweep_gravity_tolerance: return ConfigKey{"sweep", "gravity_tolerance"};
    case Setting::sweep_max_duration_s: return ConfigKey{"sweep", "max_duration_s"};
    case Setting::fit_max_condition: return ConfigKey{"fit", "max_condition"};
    case Setting::max_fit_residual_rms_deg: return ConfigKey{"fit", "max_residual_rms_deg"};
    case Setting::station_inclination_deg: return ConfigKey{"station", "inclination_tolerance_deg"};
    case Setting::station_azimuth_deg: return ConfigKey{"station", "azimuth_tolerance_deg"};
    case Setting::station_hysteresis: return ConfigKey{"station", "hysteresis"};
    case Setting::station_window_frames: return ConfigKey{"station", "window_frames"};
    case Setting::reference_azimuth_deg: return ConfigKey{"reference", "azimuth_deg"};
    case Setting::reference_mode: return ConfigKey{"reference", "mode"};
    case Setting::north_declination_deg: return ConfigKey{"north", "declination_deg"};
    case Setting::north_grid_convergence_deg: return ConfigKey{"north", "grid_convergence_deg"};
    case Setting::reference_field_total: return ConfigKey{"field", "total_nt"};
    case Setting::reference_field_dip_deg: return ConfigKey{"field", "dip_deg"};
    case Setting::qc_gravity_tolerance_g: return ConfigKey{"qc", "gravity_tolerance_g"};
    case Setting::qc_field_tolerance_nt: return ConfigKey{"qc", "field_tolerance_nt"};
    case Setting::qc_dip_tolerance_deg: return ConfigKey{"qc", "dip_tolerance_deg"};
    case Setting::vector_max_stations: return ConfigKey{"vector", "max_stations"};
    case Setting::vector_same_station_inclination_deg: return ConfigKey{"vector", "same_station_inclination_deg"};
    case Setting::vector_same_station_azimuth_deg: return ConfigKey{"vector", "same_station_azimuth_deg"};
    case Setting::vector_frames_per_sector: return ConfigKey{"vector", "frames_per_sector"};
    case Setting::vector_max_bias_sigma_nt: return ConfigKey{"vector", "max_bias_sigma_nt"};
    case Setting::vector_max_azimuth_sigma_deg: return ConfigKey{"vector", "max_azimuth_sigma_deg"};
    case Setting::still_time_s: return ConfigKey{"station_survey", "still_time_s"};
    case Setting::still_max_toolface_change_deg: return ConfigKey{"station_survey", "max_toolface_change_deg"};
    case Setting::still_gravity_tolerance_g: return ConfigKey{"station_survey", "gravity_tolerance_g"};
    case Setting::still_max_gravity_axis_change_g: return ConfigKey{"station_survey", "max_gravity_axis_change_g"};
    case Setting::still_command_window_s: return ConfigKey{"station_survey", "command_window_s"};
    case Setting::qc_gravity_reference_g:  // not configurable: 1 g
    case Setting::max_frame_rate_hz:       // not configurable: core's default
      return std::nullopt;
  }
  return std::nullopt;
}

DaemonConfig load_config_file(const std::string& path, std::optional<double> today_decimal_year) {
  ConfigReader r = ConfigReader::from_file(path);
  return read(r, today_decimal_year, nullptr);
}

DaemonConfig load_config_string(std::string_view text, const std::string& name,
                                std::optional<double> today_decimal_year, const std::string* calibration_file_text) {
  ConfigReader r = ConfigReader::from_string(text, name);
  return read(r, today_decimal_year, calibration_file_text);
}

}  // namespace mwd::daemon
