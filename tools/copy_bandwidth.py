#!/usr/bin/env python3
"""Device-to-device copy bandwidth (read + write) of the GPU, the roofline's limit:
median of 20 copies of 2 GiB timed with CUDA events after warm-up. Prints bytes/s.
Uses PyTorch (present on the GPU machine); not part of the build."""
import statistics

import torch


def main():
    n = 2**29  # fp32 elements: 2 GiB per buffer
    src = torch.ones(n, device="cuda")
    dst = torch.empty_like(src)
    for _ in range(5):
        dst.copy_(src)
    times = []
    for _ in range(20):
        start, end = torch.cuda.Event(enable_timing=True), torch.cuda.Event(enable_timing=True)
        start.record()
        dst.copy_(src)
        end.record()
        end.synchronize()
        times.append(start.elapsed_time(end) * 1e-3)
    print(f"{2 * 4 * n / statistics.median(times):.4e}")


if __name__ == "__main__":
    main()
