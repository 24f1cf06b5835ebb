// Typed errors of ropenet. The CLI maps each to an exit code and prints its one-line message.
// Exit codes (DESIGN §5): 0 ok · 2 usage · 3 bad input · 4 no valid net · 5 no safe hoist plan.
#pragma once

#include <stdexcept>
#include <string>

namespace ropenet {

/// Documented process exit codes.
enum class ExitCode : int {
  kOk = 0,
  kInvalid = 1,       ///< `ropenet validate`: an invariant does not hold
  kUsage = 2,         ///< bad command line or options
  kBadInput = 3,      ///< the input mesh cannot be read or is not a usable mesh
  kNoNet = 4,         ///< no valid net could be built (or a stage is not implemented yet)
  kNoSafeHoist = 5,   ///< a net was written but no hoisting plan keeps every edge under its limit
  kInternal = 70,     ///< a bug: an unexpected exception
  kInterrupted = 130, ///< `ropenet batch` stopped by SIGINT or SIGTERM (finished models are kept)
};

/// Base of every error ropenet raises on purpose.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad command line or option value.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& message) : Error(ExitCode::kUsage, message) {}
};

/// Unreadable or unusable input. The message reads "FILE:LINE: reason" or "FILE: reason".
class InputError : public Error {
 public:
  InputError(const std::string& file, long line, const std::string& reason)
      : Error(ExitCode::kBadInput, format(file, line, reason)), file_(file), line_(line),
        reason_(reason) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }  ///< 0 when the reason is not tied to a line
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, long line, const std::string& reason) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason;
  }
  std::string file_;
  long line_;
  std::string reason_;
};

/// No net satisfying the invariants could be built.
class NoNetError : public Error {
 public:
  explicit NoNetError(const std::string& message) : Error(ExitCode::kNoNet, message) {}
};

/// A pipeline stage that does not exist yet: the run stops rather than invent data.
class NotImplementedError : public NoNetError {
 public:
  explicit NotImplementedError(const std::string& stage)
      : NoNetError("stage " + stage + " is not implemented yet"), stage_(stage) {}
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

/// Output folder problems (exists and is not ours, cannot be written).
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error(ExitCode::kUsage, message) {}
};

/// A batch stopped by a signal; what finished is kept, and the next run resumes from there.
class InterruptedError : public Error {
 public:
  explicit InterruptedError(const std::string& message) : Error(ExitCode::kInterrupted, message) {}
};

}  // namespace ropenet
