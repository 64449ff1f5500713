#pragma once
// The one exception hierarchy of Fenestra. Every public function that can fail on bad input says
// in its header which of these it throws. `fenestra-cli` maps them to exit codes (exitCode()) and
// prints what() as a one-line message that names the file and the problem.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace fenestra {

enum class ErrorKind : int {
    InvalidArgument = 2,  // a parameter or edit that cannot be applied (split outside a shape, k too large)
    Io = 3,               // a file that cannot be opened, read or written
    Parse = 4,            // a file whose content is malformed or truncated
    Unsupported = 5,      // a valid file in a format or version we do not read (LAZ, newer project)
    InvalidState = 6,     // an operation that does not apply to the document as it is (empty selection)
};

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), m_kind(kind) {}
    ErrorKind kind() const { return m_kind; }
    int exitCode() const { return static_cast<int>(m_kind); }

private:
    ErrorKind m_kind;
};

class InvalidArgumentError : public Error {
public:
    explicit InvalidArgumentError(const std::string& message) : Error(ErrorKind::InvalidArgument, message) {}
};

class InvalidStateError : public Error {
public:
    explicit InvalidStateError(const std::string& message) : Error(ErrorKind::InvalidState, message) {}
};

/// A file problem. The message always starts with the file's path.
class FileError : public Error {
public:
    FileError(ErrorKind kind, const std::string& path, const std::string& problem)
        : Error(kind, path + ": " + problem), m_path(path) {}
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

class IoError : public FileError {
public:
    IoError(const std::string& path, const std::string& problem) : FileError(ErrorKind::Io, path, problem) {}
};

/// Malformed content. `where` is a human-readable location such as "line 12, column 4" or
/// "byte 1048576"; it may be empty when the problem concerns the whole file.
class ParseError : public FileError {
public:
    ParseError(const std::string& path, const std::string& where, const std::string& problem)
        : FileError(ErrorKind::Parse, path, where.empty() ? problem : where + ": " + problem) {}
};

class UnsupportedError : public FileError {
public:
    UnsupportedError(const std::string& path, const std::string& problem)
        : FileError(ErrorKind::Unsupported, path, problem) {}
};

}  // namespace fenestra
