#include "daemon/record_config.hpp"

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon {

void read_record_config(ConfigReader& r, RecordConfig& c) {
  c.enabled = r.boolean("record", "enabled", c.enabled);
  c.directory = r.string("record", "directory", c.directory);
  if (!c.directory.empty() && c.directory.front() != '/')
    r.fail("record", "directory", "must be an absolute path (or left out: the state directory's recordings/)");
  c.max_mib = r.number("record", "max_mib", c.max_mib, 0.01, 16.0 * 1024 * 1024);
  c.min_free_percent = r.number("record", "min_free_percent", c.min_free_percent, 0.0, 90.0);
  c.file_hours = r.number("record", "file_hours", c.file_hours, 0.01, 168.0);
  c.file_mib = r.number("record", "file_mib", c.file_mib, 0.01, 4096.0);
  if (c.file_mib > c.max_mib) r.fail("record", "file_mib", "must not exceed record.max_mib");
  c.flush_interval_s = r.number("record", "flush_interval_s", c.flush_interval_s, 0.05, 60.0);
  c.zstd_level = static_cast<int>(r.integer("record", "zstd_level", c.zstd_level, 0, 19));
  c.queue_records = static_cast<std::size_t>(
      r.integer("record", "queue_records", static_cast<std::int64_t>(c.queue_records), 1024, 1 << 24));
}

}  // namespace mwd::daemon
