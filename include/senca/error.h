// The failures senca reports: bad input (the command exits 2) and a render that could not
// finish (exit 1). Part of the library's public API (senca/senca.h); senca's own code throws
// these same types (src/core/error.h).
#pragma once

#include <stdexcept>
#include <string>

// What libsenca.so exports (everything else in it is hidden).
#ifndef SENCA_API
#define SENCA_API __attribute__((visibility("default")))
#endif

namespace senca {

// Every failure senca reports, by the command (its message on one line) and by the library.
class SENCA_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Something wrong with what the user gave us: a file, a key, a value, an option.
// what() is the whole one-line message, "FILE:LINE: what is wrong" (":LINE" when known);
// file() and line() say where (line 0: not known), message() what.
class SENCA_API InputError : public Error {
public:
    InputError(const std::string& file, int line, const std::string& message)
        : Error(format(file, line, message)), file_(file), line_(line), message_(message) {}
    explicit InputError(const std::string& message) : Error(message), line_(0), message_(message) {}

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& message() const { return message_; }

private:
    static std::string format(const std::string& file, int line, const std::string& message) {
        std::string s;
        s.append(file);
        if (line > 0) s.append(":").append(std::to_string(line));
        if (!s.empty()) s.append(": ");
        s.append(message);
        return s;
    }
    std::string file_;
    int line_;
    std::string message_;
};

// The input was fine but the render could not finish (no OpenGL context, out of memory, an
// unwritable output).
class SENCA_API RenderError : public Error {
public:
    using Error::Error;
};

}  // namespace senca
