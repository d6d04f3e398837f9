// The two kinds of failure the command reports: bad input (exit 2) and a failed render (exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace senca {

// Something wrong with what the user gave us: a file, a key, a value, an option.
// what() is the whole one-line message, "FILE:LINE: what is wrong" (":LINE" when known).
class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, int line, const std::string& message)
        : std::runtime_error(format(file, line, message)), file_(file), line_(line), message_(message) {}
    explicit InputError(const std::string& message) : std::runtime_error(message), line_(0), message_(message) {}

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

// The input was fine but the render could not finish (out of memory, an unwritable output).
class RenderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace senca
