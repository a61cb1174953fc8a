#include "record/recording_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/crc32.hpp"
#include "record/block_codec.hpp"
#include "record/little_endian.hpp"

namespace mwd::record {

namespace {

bool write_all(int fd, std::string_view b, std::string& error) {
  while (!b.empty()) {
    const ssize_t n = ::write(fd, b.data(), b.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      error = std::strerror(errno);
      return false;
    }
    b.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// Where the next intact block (a header that parses, all its bytes there,
// its CRC right) starts at or after from; npos when there is none.
std::size_t find_intact_block(std::string_view all, std::size_t from) {
  for (std::size_t pos = from;; ++pos) {
    pos = all.find(kBlockMagic, pos);
    if (pos == std::string_view::npos) return pos;
    BlockHeader h;
    std::string e;
    const std::string_view rest = all.substr(pos);
    if (parse_block_header(rest, h, e) == BlockStatus::ok && rest.size() >= kBlockHeaderBytes + h.stored_bytes) {
      if (crc32(rest.substr(0, 20), rest.substr(kBlockHeaderBytes, h.stored_bytes)) == h.crc) return pos;
    }
  }
}

}  // namespace

std::string encode_file_header(std::string_view header_json) {
  std::string out(kFileMagic);
  put_u16(out, kFormatVersion);
  put_u16(out, 0);
  put_u32(out, static_cast<std::uint32_t>(header_json.size()));
  put_u32(out, crc32(std::string_view(out).substr(8, 8), header_json));
  out += header_json;
  return out;
}

bool RecordingFileWriter::create(const std::string& path, std::string_view header_json, std::string& error) {
  close();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
  if (fd < 0) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  const std::string header = encode_file_header(header_json);
  if (!write_all(fd, header, error) || ::fdatasync(fd) != 0) {
    if (error.empty()) error = std::strerror(errno);
    error = path + ": " + error;
    ::close(fd);
    ::unlink(path.c_str());
    return false;
  }
  fd_ = fd;
  bytes_ = header.size();
  path_ = path;
  return true;
}

bool RecordingFileWriter::append(std::string_view block, std::string& error) {
  if (fd_ < 0) {
    error = "no recording file is open";
    return false;
  }
  if (write_all(fd_, block, error)) {
    bytes_ += block.size();
    return true;
  }
  // Leave whole blocks only: a reader then sees a clean end, not damage.
  const int saved = errno;
  if (::ftruncate(fd_, static_cast<off_t>(bytes_)) == 0) ::lseek(fd_, static_cast<off_t>(bytes_), SEEK_SET);
  errno = saved;
  error = path_ + ": " + error;
  return false;
}

bool RecordingFileWriter::sync(std::string& error) {
  if (fd_ < 0) return true;
  if (::fdatasync(fd_) == 0) return true;
  error = path_ + ": fdatasync: " + std::strerror(errno);
  return false;
}

void RecordingFileWriter::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool RecordingReader::open(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    error = path + ": read error: " + std::strerror(errno);
    return false;
  }
  return open_bytes(std::move(ss).str(), path, error);
}

bool RecordingReader::open_bytes(std::string bytes, std::string name, std::string& error) {
  bytes_ = std::move(bytes);
  name_ = std::move(name);
  header_json_.clear();
  version_ = 0;
  at_ = 0;
  blocks_ = damaged_bytes_ = 0;
  problem_.clear();
  problem_offset_ = 0;
  resync_ = false;
  return parse_header(error);
}

bool RecordingReader::parse_header(std::string& error) {
  const std::string_view b = bytes_;
  auto fail = [&](std::size_t offset, const std::string& what) {
    error = name_ + ": offset " + std::to_string(offset) + ": " + what;
    return false;
  };
  if (b.size() < kFileMagic.size() || b.substr(0, kFileMagic.size()) != kFileMagic)
    return fail(0, "not an mwdd recording (no MWDREC header)");
  if (b.size() < kFileHeaderBytes) return fail(b.size(), "truncated in the file header");
  version_ = static_cast<std::uint16_t>(static_cast<unsigned char>(b[8]) | static_cast<unsigned char>(b[9]) << 8);
  if (version_ < kOldestFormatVersion || version_ > kFormatVersion)
    return fail(8, "recording format version " + std::to_string(version_) + " is not supported (this mwdctl reads " +
                       std::to_string(kOldestFormatVersion) + " to " + std::to_string(kFormatVersion) + ")");
  const std::uint32_t json_bytes = get_u32(b, 12);
  if (json_bytes > kMaxHeaderJsonBytes) return fail(12, "impossible header length");
  if (b.size() < kFileHeaderBytes + json_bytes)
    return fail(b.size(),
                "truncated in the header (" + std::to_string(kFileHeaderBytes + json_bytes) + " bytes needed)");
  if (crc32(b.substr(8, 8), b.substr(kFileHeaderBytes, json_bytes)) != get_u32(b, 16))
    return fail(16, "header checksum mismatch");
  header_json_ = std::string(b.substr(kFileHeaderBytes, json_bytes));
  const auto doc = nlohmann::json::parse(header_json_, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return fail(kFileHeaderBytes, "the header is not a JSON object");
  at_ = kFileHeaderBytes + json_bytes;
  return true;
}

void RecordingReader::set_problem(std::uint64_t offset, const std::string& what) {
  problem_offset_ = offset;
  problem_ = name_ + ": offset " + std::to_string(offset) + ": " + what;
}

RecordingReader::Step RecordingReader::next(std::vector<Record>& out) {
  const std::string_view all = bytes_;
  if (resync_) {
    // After damage: the next place where an intact block starts.
    const std::size_t pos = find_intact_block(all, at_);
    resync_ = false;
    if (pos == std::string_view::npos) {
      damaged_bytes_ += all.size() - at_;
      at_ = all.size();
      return Step::end;
    }
    damaged_bytes_ += pos - at_;
    at_ = pos;
  }
  if (at_ >= all.size()) return Step::end;
  const std::string_view rest = all.substr(at_);
  BlockHeader h;
  std::string error;
  switch (parse_block_header(rest, h, error)) {
    case BlockStatus::need_more:
      set_problem(at_, "truncated: " + std::to_string(rest.size()) + " bytes of a block header");
      damaged_bytes_ += rest.size();
      at_ = all.size();
      return Step::end;
    case BlockStatus::bad:
      set_problem(at_, error);
      resync_ = true;
      ++at_;  // the damage starts here: counted, and the search for the next block starts after it
      ++damaged_bytes_;
      return Step::damaged;
    case BlockStatus::ok: break;
  }
  if (rest.size() < kBlockHeaderBytes + h.stored_bytes) {
    // A length that runs past the end is a truncated last block, unless an
    // intact block follows: then the length itself is damaged.
    if (find_intact_block(all, at_ + 1) != std::string_view::npos) {
      set_problem(at_, "damaged block length: " + std::to_string(h.stored_bytes) +
                           " bytes would run past the end of the file, and an intact block follows");
      resync_ = true;
      ++at_;
      ++damaged_bytes_;
      return Step::damaged;
    }
    set_problem(at_, "truncated: the block needs " + std::to_string(kBlockHeaderBytes + h.stored_bytes) + " bytes, " +
                         std::to_string(rest.size()) + " are left");
    damaged_bytes_ += rest.size();
    at_ = all.size();
    return Step::end;
  }
  if (!decode_block(rest, h, out, error, version_)) {
    set_problem(at_, error);
    resync_ = true;
    ++at_;
    ++damaged_bytes_;
    return Step::damaged;
  }
  at_ += kBlockHeaderBytes + h.stored_bytes;
  ++blocks_;
  return Step::block;
}

}  // namespace mwd::record
