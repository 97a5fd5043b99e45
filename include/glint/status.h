// Error and warning plumbing shared by every glint stage.
// Bad input and environment failures travel as Result<T> errors or Diagnostics warnings;
// no glint library function throws across a module boundary or exits the process.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace glint {

// A failure with a human-readable message in glint's format:
//   "<asset>: <json path>: <problem>; <consequence>"
struct Error {
    std::string message;
};

// Either a value or an Error. Check ok() before value(); value() on an error is a
// programmer bug.
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : value_(std::move(value)) {}
    Result(Error error) : error_(std::move(error)) {}

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }

    T& value() & { return *value_; }
    const T& value() const& { return *value_; }
    T&& value() && { return std::move(*value_); }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() & { return *value_; }
    const T& operator*() const& { return *value_; }

    // The error; empty message when ok().
    const Error& error() const { return error_; }

private:
    std::optional<T> value_;
    Error error_;
};

// Result for operations that produce nothing but can fail.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)), failed_(true) {}
    static Status success() { return Status(); }

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return error_; }

private:
    Error error_;
    bool failed_ = false;
};

// Warnings collected while a stage runs. Each entry is one complete line in glint's
// message format. The collector never throws and is not thread-safe: stages that run in
// parallel gather their own and merge.
struct Diagnostics {
    std::vector<std::string> warnings;

    void warn(std::string message) { warnings.push_back(std::move(message)); }
    void merge(const Diagnostics& other) {
        warnings.insert(warnings.end(), other.warnings.begin(), other.warnings.end());
    }
    bool empty() const { return warnings.empty(); }
};

}  // namespace glint
