#pragma once
/// Errors of capflow and the always-on checks of CUDA return codes.

#include <stdexcept>
#include <string>

namespace capflow {

/// Any failure that stops a run; the command prints what() and exits 1.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad input found before any work starts: names the scene key and the allowed range.
/// The command exits with code 2 (DESIGN.md, exit codes).
class InputError : public Error {
public:
    InputError(const std::string& key, const std::string& message)
        : Error("scene key '" + key + "': " + message), m_key(key)
    {
    }
    const std::string& key() const { return m_key; }

private:
    std::string m_key;
};

/// Throws Error with the failing expression, file and line when a CUDA call fails.
void throw_cuda_error(int code, const char* what, const char* file, int line);

/// Checks the last launch (and, in debug builds, waits for it) with file and line.
void check_last_launch(const char* file, int line);

} // namespace capflow

#if defined(CAPFLOW_USE_CUDA)
#define CAPFLOW_CUDA_CHECK(expr)                                                                   \
    do {                                                                                           \
        const auto capflow_status_ = (expr);                                                       \
        if (capflow_status_ != 0)                                                                  \
            ::capflow::throw_cuda_error(static_cast<int>(capflow_status_), #expr, __FILE__,        \
                                        __LINE__);                                                 \
    } while (0)
#define CAPFLOW_CHECK_LAUNCH() ::capflow::check_last_launch(__FILE__, __LINE__)
#else
#define CAPFLOW_CHECK_LAUNCH()
#endif
