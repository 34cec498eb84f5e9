#pragma once
/// Times device work: CUDA events on the GPU backend, a steady clock on the CPU.

#include <memory>
#include <string>
#include <utility>
#include <vector>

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

/// Times the stages of a chain of device work queued in the current stream, step by
/// step: begin() at a step's start, mark(stage) after each stage's work is queued, and
/// finish() after any number of steps, which waits for them and adds each stage's time
/// since the mark before to its list. The host keeps queuing steps ahead of the device
/// until finish(). On the GPU the marks are events in the stream (the chain's own time,
/// gaps between its kernels included); on the CPU the work has run when mark() is called.
class StageClock {
public:
    StageClock();
    ~StageClock();
    StageClock(const StageClock&) = delete;
    StageClock& operator=(const StageClock&) = delete;

    void begin();
    void mark(const char* stage);
    void finish();
    /// The stages in the order first marked, with the median of their times in seconds.
    std::vector<std::pair<std::string, double>> medians() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace capflow
