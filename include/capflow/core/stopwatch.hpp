#pragma once
/// Times device work: CUDA events on the GPU backend, a steady clock on the CPU.

#include <memory>

namespace capflow {

class Stopwatch {
public:
    Stopwatch();
    ~Stopwatch();
    Stopwatch(const Stopwatch&) = delete;
    Stopwatch& operator=(const Stopwatch&) = delete;

    void start();
    /// Stops, waits for the device, and returns the elapsed time in seconds.
    double stop();

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace capflow
