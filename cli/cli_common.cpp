#include "cli/cli_common.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <mutex>

#include "cli/commands.h"
#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/json_text.h"

namespace fgc::cli {

std::string DataDir() {
  if (const char* env = std::getenv("FGC_DATA_DIR")) return env;
  return FGC_DEFAULT_DATA_DIR;
}

std::string ScriptsDir() {
  if (const char* env = std::getenv("FGC_SCRIPTS_DIR")) return env;
  return FGC_DEFAULT_SCRIPTS_DIR;
}

std::string DefaultRobotPath() { return DataDir() + "/robots/ef1.yaml"; }

std::vector<double> ParseListFlag(const std::string& flag, const std::string& value,
                                  std::size_t expected_count) {
  try {
    return util::ParseDoubleList(value, flag, expected_count);
  } catch (const util::Error& e) {
    throw UsageError(e.what());
  }
}

std::array<double, 3> ParseVec3Flag(const std::string& flag, const std::string& value) {
  std::vector<double> v = ParseListFlag(flag, value, 3);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> ParseNamesFlag(const std::string& flag, const std::string& value) {
  try {
    return util::SplitNames(value);
  } catch (const util::Error& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

std::vector<int> ParseIdsFlag(const std::string& flag, const std::string& value) {
  auto id = [&](const std::string& item, const std::string& digits) {
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError(flag + ": expected tag ids like 0,1,4-7, got '" + item + "'");
    return std::stoi(digits);
  };
  std::vector<int> ids;
  for (const std::string& item : ParseNamesFlag(flag, value)) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(id(item, item));
      continue;
    }
    const int a = id(item, item.substr(0, dash)), b = id(item, item.substr(dash + 1));
    if (b < a || b - a > 1000)
      throw UsageError(flag + ": expected a range FIRST-LAST of at most 1001 ids, got '" + item +
                       "'");
    for (int i = a; i <= b; ++i) ids.push_back(i);
  }
  return ids;
}

void CheckOutputsAreNotInputs(const std::vector<PathArg>& inputs,
                              const std::vector<PathArg>& outputs) {
  // stat() follows symlinks and resolves ., .. and relative paths, so (st_dev, st_ino) is the
  // identity of the file (or folder) itself, whatever path or hard link names it.
  for (const PathArg& in : inputs) {
    struct stat si {};
    if (in.path.empty() || ::stat(in.path.c_str(), &si) != 0) continue;
    for (const PathArg& out : outputs) {
      struct stat so {};
      if (out.path.empty() || ::stat(out.path.c_str(), &so) != 0) continue;
      if (si.st_dev == so.st_dev && si.st_ino == so.st_ino)
        throw UsageError(out.what + ": " + out.path +
                         (out.path == in.path
                              ? " is also the input " + in.what
                              : " is the same file as the input " + in.what + " " + in.path) +
                         "; writing it would destroy the input, expected another output path");
    }
  }
}

std::string TerminalSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  auto hex = [&out](unsigned char c) {
    static const char* const kDigits = "0123456789abcdef";
    out += "\\x";
    out += kDigits[c >> 4];
    out += kDigits[c & 0xf];
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f)
        hex(c);
      else
        out += static_cast<char>(c);
      ++i;
      continue;
    }
    // Length of a well-formed UTF-8 sequence and the range of its second byte (no overlongs,
    // no surrogates, nothing above U+10FFFF).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      ok = k == 1 ? b >= lo && b <= hi : (b & 0xc0) == 0x80;
    }
    const bool c1 = ok && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (!ok) {
      hex(c);
      ++i;
    } else if (c1) {
      hex(c);
      hex(static_cast<unsigned char>(text[i + 1]));
      i += 2;
    } else {
      out.append(text, i, len);
      i += len;
    }
  }
  return out;
}

// Collects what std::cerr gets and hands it on, through TerminalSafe, at each line end and each
// flush (std::cerr flushes after every <<, so a UTF-8 character is only split when the program
// itself cut it). Locked: std::cerr may be written from several threads (library logging).
class TerminalSafeStderr::Buffer : public std::streambuf {
 public:
  explicit Buffer(std::streambuf* sink) : sink_(sink) {}
  ~Buffer() override { Emit(); }

 protected:
  int_type overflow(int_type ch) override {
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    const char c = traits_type::to_char_type(ch);
    return xsputn(&c, 1) == 1 ? ch : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::streamsize i = 0; i < n; ++i) {
      if (s[i] != '\n') {
        pending_ += s[i];
        continue;
      }
      Emit();
      if (traits_type::eq_int_type(sink_->sputc('\n'), traits_type::eof())) return i;
    }
    return n;
  }
  int sync() override {
    const std::lock_guard<std::mutex> lock(mutex_);
    Emit();
    return sink_->pubsync();
  }

 private:
  void Emit() {  // (mutex_ held, or the destructor)
    if (pending_.empty()) return;
    const std::string safe = TerminalSafe(pending_);
    pending_.clear();
    sink_->sputn(safe.data(), static_cast<std::streamsize>(safe.size()));
  }
  std::streambuf* sink_;
  std::string pending_;
  std::mutex mutex_;
};

TerminalSafeStderr::TerminalSafeStderr()
    : buffer_(std::make_unique<Buffer>(std::cerr.rdbuf())), original_(std::cerr.rdbuf()) {
  std::cerr.rdbuf(buffer_.get());
}

TerminalSafeStderr::~TerminalSafeStderr() {
  std::cerr.flush();
  std::cerr.rdbuf(original_);
}

void PrintJson(const nlohmann::json& j) { std::cout << util::JsonText(j) << std::flush; }

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  util::WriteFileAtomic(path, util::JsonText(j));
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool RunPython(const std::string& script_path, const std::vector<std::string>& args) {
  // Debian's interpreter has python3-matplotlib; a pyenv/venv python3 first on
  // PATH may not, so prefer /usr/bin/python3 when it exists.
  const char* env = std::getenv("FGC_PYTHON");
  std::string python =
      env ? env : (::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3");
  std::string cmd = ShellQuote(python) + " " + ShellQuote(script_path);
  for (const std::string& a : args) cmd += " " + ShellQuote(a);
  int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: figure script failed (" << script_path
              << "); the CSV/JSON data were written\n";
    return false;
  }
  return true;
}

}  // namespace fgc::cli
