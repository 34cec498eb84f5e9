// What this card gives the simplest kernel of capflow's design: a D3Q19 BGK pull
// stream-collide over a fully periodic box (every cell fluid, no walls, no force),
// populations in structure-of-arrays, two buffers, one thread per cell, and the same
// pull with the collision left out (the access pattern alone). Against the card's
// device-to-device copy rate, this separates what the design costs from what capflow's
// fused kernel adds (walls, slice tables, forcing). Beside it, the same BGK update with
// in-place streaming (esoteric pull, Lehmann, Krause & Selent 2022,
// doi:10.3390/computation10060092): one buffer and 19 arrays where capflow streams
// between two (38 arrays), the same bytes per update; whether the card rewards the
// smaller footprint. Last, the same pull + BGK in capflow's tube (bounce-back walls,
// solid cells that skip or fill their sectors, threads only on the sectors that hold
// fluid, or only the fluid cells stored): what the geometry alone costs.
// Not part of the build; on the GPU machine:
//   nvcc -O3 -arch=sm_90 -std=c++17 tools/pull_ceiling.cu -o pull_ceiling && ./pull_ceiling
// (./pull_ceiling --profile: one timed launch of each kernel, for Nsight Compute).
// Times with CUDA events after warm-up, medians of 7 repeats.
#include <cuda_runtime.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <vector>

namespace {

#define CHECK(call)                                                                                \
    do {                                                                                           \
        cudaError_t e = (call);                                                                    \
        if (e != cudaSuccess) {                                                                    \
            std::fprintf(stderr, "%s: %s\n", #call, cudaGetErrorString(e));                        \
            std::exit(1);                                                                          \
        }                                                                                          \
    } while (0)

// D3Q19: rest, 6 faces, 12 edges (weights 1/3, 1/18, 1/36); constant after unrolling.
__host__ __device__ constexpr int cx(int q)
{
    constexpr int v[19] = {0, 1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0};
    return v[q];
}
__host__ __device__ constexpr int cy(int q)
{
    constexpr int v[19] = {0, 0, 0, 1, -1, 0, 0, 1, -1, -1, 1, 0, 0, 0, 0, 1, -1, 1, -1};
    return v[q];
}
__host__ __device__ constexpr int cz(int q)
{
    constexpr int v[19] = {0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 1, -1, -1, 1, 1, -1, -1, 1};
    return v[q];
}

struct Box {
    unsigned nx, ny, nz;
};

// BGK, tau = 0.8, shifted populations (f - w), as capflow stores them.
template <class Real>
__device__ void bgk(Real (&p)[19])
{
    const Real w[3] = {Real(1) / 3, Real(1) / 18, Real(1) / 36};
    Real rho = 0, jx = 0, jy = 0, jz = 0;
#pragma unroll
    for (int q = 0; q < 19; ++q) {
        rho += p[q];
        jx += cx(q) * p[q];
        jy += cy(q) * p[q];
        jz += cz(q) * p[q];
    }
    const Real r = Real(1) + rho, ux = jx / r, uy = jy / r, uz = jz / r;
    const Real uu = Real(1.5) * (ux * ux + uy * uy + uz * uz), omega = Real(1) / Real(0.8);
#pragma unroll
    for (int q = 0; q < 19; ++q) {
        const Real wq = w[q == 0 ? 0 : q < 7 ? 1 : 2];
        const Real cu = 3 * (cx(q) * ux + cy(q) * uy + cz(q) * uz);
        const Real eq = wq * (r * (1 + cu + Real(0.5) * cu * cu - uu) - 1);
        p[q] += omega * (eq - p[q]);
    }
}

// The cell at x + d (unit components), wrapped at every face of the box.
__device__ unsigned shifted(Box b, unsigned cell, unsigned x, unsigned y, unsigned z, int dx,
                            int dy, int dz)
{
    const unsigned n = b.nx * b.ny * b.nz, slice = b.nx * b.ny;
    unsigned s = cell + unsigned(dx) + b.nx * unsigned(dy) + slice * unsigned(dz);
    if (dx < 0 && x == 0)
        s += b.nx;
    if (dx > 0 && x == b.nx - 1)
        s -= b.nx;
    if (dy < 0 && y == 0)
        s += slice;
    if (dy > 0 && y == b.ny - 1)
        s -= slice;
    if (dz < 0 && z == 0)
        s += n;
    if (dz > 0 && z == b.nz - 1)
        s -= n;
    return s;
}

template <class Real, bool collide>
__device__ void update(const Real* __restrict__ f, Real* __restrict__ g, Box b, unsigned cell)
{
    const unsigned n = b.nx * b.ny * b.nz;
    const unsigned row = cell / b.nx, z = row / b.ny, x = cell - row * b.nx, y = row - z * b.ny;
    Real p[19];
#pragma unroll
    for (int q = 0; q < 19; ++q)
        p[q] = f[size_t(q) * n + shifted(b, cell, x, y, z, -cx(q), -cy(q), -cz(q))];
    if (collide)
        bgk(p);
#pragma unroll
    for (int q = 0; q < 19; ++q)
        g[size_t(q) * n + cell] = p[q];
}

// Esoteric pull: q and q + 1 (odd q) are opposite; a cell reads and writes the same 19
// places, its own for one of each pair and x + c_q's for the other, the roles swapping
// with the parity of the step, so one buffer suffices and no two threads touch a place.
template <class Real, int block, int min_blocks>
__global__ void __launch_bounds__(block, min_blocks)
    esoteric_pull_kernel(Real* __restrict__ f, Box b, bool odd)
{
    const unsigned n = b.nx * b.ny * b.nz;
    const unsigned cell = blockIdx.x * block + threadIdx.x;
    if (cell >= n)
        return;
    const unsigned row = cell / b.nx, z = row / b.ny, x = cell - row * b.nx, y = row - z * b.ny;
    unsigned next[19];
    Real p[19];
    p[0] = f[cell];
#pragma unroll
    for (int q = 1; q < 19; q += 2) {
        next[q] = shifted(b, cell, x, y, z, cx(q), cy(q), cz(q));
        p[q] = f[size_t(odd ? q : q + 1) * n + cell];
        p[q + 1] = f[size_t(odd ? q + 1 : q) * n + next[q]];
    }
    bgk(p);
    f[cell] = p[0];
#pragma unroll
    for (int q = 1; q < 19; q += 2) {
        f[size_t(odd ? q + 1 : q) * n + next[q]] = p[q];
        f[size_t(odd ? q : q + 1) * n + cell] = p[q + 1];
    }
}

// The tube of capflow's benchmark: the circle inscribed in the box's cross-section is
// fluid, the 21 % outside it solid. The mask is arithmetic here, where capflow reads
// per-slice tables, so what this costs beside the periodic box is the geometry alone.
// The sectors are those of x within a row: nx is a multiple of 8 in the boxes swept.
__host__ __device__ bool in_tube(Box b, int x, int y)
{
    const float dx = x + 0.5f - 0.5f * b.nx, dy = y + 0.5f - 0.5f * b.ny, r = 0.5f * b.nx;
    return x >= 0 && y >= 0 && x < int(b.nx) && y < int(b.ny) && dx * dx + dy * dy < r * r;
}

// Pull + BGK in the tube with half-way bounce-back: a link from a solid cell takes the
// cell's own opposite population. Solid cells return without writing, or, with
// fill_sectors, write zeros where their 32-byte sector holds a fluid cell (what capflow's
// sector fill does), so that every sector written is whole.
template <class Real, bool fill_sectors>
__device__ void tube_update(const Real* __restrict__ f, Real* __restrict__ g, Box b, unsigned cell)
{
    const unsigned n = b.nx * b.ny * b.nz;
    const unsigned row = cell / b.nx, z = row / b.ny, x = cell - row * b.nx, y = row - z * b.ny;
    if (!in_tube(b, int(x), int(y))) {
        if (!fill_sectors)
            return;
        constexpr unsigned per_sector = 32 / sizeof(Real);
        const unsigned first = x & ~(per_sector - 1);
        bool shared = false;
        for (unsigned i = 0; i < per_sector; ++i)
            shared |= in_tube(b, int(first + i), int(y));
        if (shared) {
#pragma unroll
            for (int q = 0; q < 19; ++q)
                g[size_t(q) * n + cell] = 0;
        }
        return;
    }
    Real p[19];
#pragma unroll
    for (int q = 0; q < 19; ++q) {
        constexpr int opposite[19] = {0, 2,  1,  4,  3,  6,  5,  8,  7, 10,
                                      9, 12, 11, 14, 13, 16, 15, 18, 17};
        p[q] = in_tube(b, int(x) - cx(q), int(y) - cy(q))
                   ? f[size_t(q) * n + shifted(b, cell, x, y, z, -cx(q), -cy(q), -cz(q))]
                   : f[size_t(opposite[q]) * n + cell];
    }
    bgk(p);
#pragma unroll
    for (int q = 0; q < 19; ++q)
        g[size_t(q) * n + cell] = p[q];
}

// One thread per cell of the box.
template <class Real, bool fill_sectors, int block, int min_blocks>
__global__ void __launch_bounds__(block, min_blocks)
    tube_kernel(const Real* __restrict__ f, Real* __restrict__ g, Box b)
{
    const unsigned cell = blockIdx.x * block + threadIdx.x;
    if (cell < b.nx * b.ny * b.nz)
        tube_update<Real, fill_sectors>(f, g, b, cell);
}

// One thread per cell of the sectors that hold fluid (a slice's list of them, in order,
// the same in every slice): no warp of only solid cells, the list read from cache.
template <class Real, int block, int min_blocks>
__global__ void __launch_bounds__(block, min_blocks)
    tube_sectors_kernel(const Real* __restrict__ f, Real* __restrict__ g, Box b,
                        const unsigned* __restrict__ slice_cells, unsigned per_slice)
{
    const unsigned t = blockIdx.x * block + threadIdx.x;
    if (t >= per_slice * b.nz)
        return;
    const unsigned z = t / per_slice;
    tube_update<Real, true>(f, g, b, z * b.nx * b.ny + slice_cells[t - z * per_slice]);
}

// The tube with only its fluid cells stored: each slice's fluid cells in row order, one
// after the other, and slice after slice; a row's fluid is the contiguous range
// [first_x, end_x) starting at compact index row_start. A thread per fluid cell, every
// lane of a warp fluid; the in-plane neighbour's index comes from the three rows' entries
// (a few hundred bytes, in cache), the z neighbour's from the slice stride. Whether the
// box's solid fifth, not the walls, is what the tube costs.
struct DenseTube {
    const int* first_x;
    const int* end_x;
    const int* row_start;
    const unsigned* cell_xy; // x | y << 16 of each compact index of a slice
    unsigned per_slice, ny, nz;
};

// A slot of the aligned dense tube that holds no cell (its thread writes zeros).
constexpr unsigned padding_slot = 0xffffffffu;

// The compact index within a slice of (x, y), or -1 where (x, y) is solid.
__host__ __device__ int dense_index(const DenseTube& t, int x, int y)
{
    if (y < 0 || y >= int(t.ny) || x < t.first_x[y] || x >= t.end_x[y])
        return -1;
    return t.row_start[y] + x - t.first_x[y];
}

template <class Real, int block, int min_blocks>
__global__ void __launch_bounds__(block, min_blocks)
    tube_dense_kernel(const Real* __restrict__ f, Real* __restrict__ g, DenseTube t)
{
    const unsigned n = t.per_slice * t.nz;
    const unsigned cell = blockIdx.x * block + threadIdx.x;
    if (cell >= n)
        return;
    const unsigned z = cell / t.per_slice, xy = t.cell_xy[cell - z * t.per_slice];
    if (xy == padding_slot) {
        // Padding is written (the rest state), so that no sector is written in part: a
        // partial sector is read back from memory before it is stored.
#pragma unroll
        for (int q = 0; q < 19; ++q)
            g[size_t(q) * n + cell] = Real(0);
        return;
    }
    const int x = int(xy & 0xffff), y = int(xy >> 16);
    Real p[19];
#pragma unroll
    for (int q = 0; q < 19; ++q) {
        constexpr int opposite[19] = {0, 2,  1,  4,  3,  6,  5,  8,  7, 10,
                                      9, 12, 11, 14, 13, 16, 15, 18, 17};
        const int j = dense_index(t, x - cx(q), y - cy(q));
        const unsigned zs = cz(q) > 0   ? (z == 0 ? t.nz - 1 : z - 1)
                            : cz(q) < 0 ? (z == t.nz - 1 ? 0 : z + 1)
                                        : z;
        p[q] = j >= 0 ? f[size_t(q) * n + zs * t.per_slice + unsigned(j)]
                      : f[size_t(opposite[q]) * n + cell];
    }
    bgk(p);
#pragma unroll
    for (int q = 0; q < 19; ++q)
        g[size_t(q) * n + cell] = p[q];
}

template <class Real, bool collide, int block, int min_blocks>
__global__ void __launch_bounds__(block, min_blocks)
    pull_kernel(const Real* __restrict__ f, Real* __restrict__ g, Box b)
{
    const unsigned cell = blockIdx.x * block + threadIdx.x;
    if (cell < b.nx * b.ny * b.nz)
        update<Real, collide>(f, g, b, cell);
}

float median(std::vector<float> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// --profile: the paper's lattice only, the box pull + BGK and the tube kernels, two
// warm-up launches and one timed, for Nsight Compute to read each kernel once.
bool profile_run = false;

template <class F>
float time_ms(F launch, int steps)
{
    cudaEvent_t start, stop;
    CHECK(cudaEventCreate(&start));
    CHECK(cudaEventCreate(&stop));
    if (profile_run)
        steps = 1;
    for (int i = 0; i < (profile_run ? 2 : 10); ++i)
        launch(i);
    std::vector<float> t;
    for (int r = 0; r < (profile_run ? 1 : 7); ++r) {
        CHECK(cudaEventRecord(start));
        for (int i = 0; i < steps; ++i)
            launch(i);
        CHECK(cudaEventRecord(stop));
        CHECK(cudaEventSynchronize(stop));
        float ms = 0;
        CHECK(cudaEventElapsedTime(&ms, start, stop));
        t.push_back(ms / steps);
    }
    CHECK(cudaGetLastError());
    return median(t);
}

double copy_rate()
{
    const size_t bytes = size_t(1) << 31;
    void *a, *b;
    CHECK(cudaMalloc(&a, bytes));
    CHECK(cudaMalloc(&b, bytes));
    CHECK(cudaMemset(a, 0, bytes));
    const float ms =
        time_ms([&](int) { CHECK(cudaMemcpyAsync(b, a, bytes, cudaMemcpyDeviceToDevice)); }, 5);
    CHECK(cudaFree(a));
    CHECK(cudaFree(b));
    return 2.0 * bytes / (ms * 1e-3);
}

// One step's time between two zeroed population buffers of n cells each: launch(from, to)
// queues a step; the buffers swap every step.
template <class Real, class Launch>
float time_two_buffers(size_t n, Launch launch)
{
    Real *f, *g;
    CHECK(cudaMalloc(&f, 19 * n * sizeof(Real)));
    CHECK(cudaMalloc(&g, 19 * n * sizeof(Real)));
    CHECK(cudaMemset(f, 0, 19 * n * sizeof(Real)));
    CHECK(cudaMemset(g, 0, 19 * n * sizeof(Real)));
    const float ms =
        time_ms([&](int i) { launch(i % 2 ? g : f, i % 2 ? f : g); }, n > 10'000'000 ? 20 : 200);
    CHECK(cudaFree(f));
    CHECK(cudaFree(g));
    return ms;
}

template <class T>
T* to_device(const std::vector<T>& host)
{
    T* device;
    CHECK(cudaMalloc(&device, host.size() * sizeof(T)));
    CHECK(cudaMemcpy(device, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice));
    return device;
}

// cells: those whose update counts (the box's, or the tube's fluid cells).
void report(const char* label, size_t real_size, Box b, int block, int min_blocks, float ms,
            double peak, double cells)
{
    const double mlups = cells / (ms * 1e-3) / 1e6;
    const double bytes = 2.0 * 19 * real_size;
    std::printf("%-9s %-5s %3ux%3ux%3u block %3d min_blocks %d: %8.4f ms %8.0f MLUPS %5.1f %% of "
                "the copy rate\n",
                label, real_size == 4 ? "fp32" : "fp64", b.nx, b.ny, b.nz, block, min_blocks, ms,
                mlups, 100 * mlups * 1e6 * bytes / peak);
}

template <class Real, bool collide, int block, int min_blocks>
void run(const char* label, Box b, double peak)
{
    const size_t n = size_t(b.nx) * b.ny * b.nz;
    const unsigned blocks = unsigned((n + block - 1) / block);
    const float ms = time_two_buffers<Real>(n, [&](const Real* from, Real* to) {
        pull_kernel<Real, collide, block, min_blocks><<<blocks, block>>>(from, to, b);
    });
    report(label, sizeof(Real), b, block, min_blocks, ms, peak, double(n));
}

template <class Real, int block, int min_blocks>
void run_in_place(Box b, double peak)
{
    const size_t n = size_t(b.nx) * b.ny * b.nz;
    Real* f;
    CHECK(cudaMalloc(&f, 19 * n * sizeof(Real)));
    CHECK(cudaMemset(f, 0, 19 * n * sizeof(Real)));
    const unsigned blocks = unsigned((n + block - 1) / block);
    const int steps = n > 10'000'000 ? 20 : 200;
    const float ms = time_ms(
        [&](int i) {
            esoteric_pull_kernel<Real, block, min_blocks><<<blocks, block>>>(f, b, i % 2);
        },
        steps);
    report("esoteric", sizeof(Real), b, block, min_blocks, ms, peak, double(n));
    CHECK(cudaFree(f));
}

// The tube's fluid cells and the cells of the 32-byte sectors that hold fluid, in one
// slice (x fastest, as in memory).
struct TubeSlice {
    size_t fluid = 0;
    std::vector<unsigned> sector_cells;
};

TubeSlice tube_slice(Box b, size_t real_size)
{
    const unsigned per_sector = unsigned(32 / real_size);
    TubeSlice s;
    for (unsigned y = 0; y < b.ny; ++y)
        for (unsigned x0 = 0; x0 < b.nx; x0 += per_sector) {
            bool shared = false;
            for (unsigned x = x0; x < x0 + per_sector; ++x) {
                s.fluid += in_tube(b, int(x), int(y));
                shared |= in_tube(b, int(x), int(y));
            }
            for (unsigned x = x0; shared && x < x0 + per_sector; ++x)
                s.sector_cells.push_back(y * b.nx + x);
        }
    return s;
}

// layout 0: box threads, solid cells skip; 1: box threads, solid cells fill their sectors;
// 2: threads on the sectors that hold fluid. MLUPS on fluid cells only, as capflow counts.
template <class Real, int layout, int block, int min_blocks>
void run_tube(Box b, double peak)
{
    const size_t n = size_t(b.nx) * b.ny * b.nz;
    const TubeSlice slice = tube_slice(b, sizeof(Real));
    unsigned* slice_cells = to_device(slice.sector_cells);
    const unsigned per_slice = unsigned(slice.sector_cells.size());
    const size_t threads = layout == 2 ? size_t(per_slice) * b.nz : n;
    const unsigned blocks = unsigned((threads + block - 1) / block);
    const float ms = time_two_buffers<Real>(n, [&](const Real* from, Real* to) {
        if constexpr (layout == 2)
            tube_sectors_kernel<Real, block, min_blocks>
                <<<blocks, block>>>(from, to, b, slice_cells, per_slice);
        else
            tube_kernel<Real, layout == 1, block, min_blocks><<<blocks, block>>>(from, to, b);
    });
    const char* label[3] = {"tube", "tube+fill", "tube-sect"};
    report(label[layout], sizeof(Real), b, block, min_blocks, ms, peak, double(slice.fluid) * b.nz);
    CHECK(cudaFree(slice_cells));
}

// The dense tube's row tables and cell list, checked on the host against the box's mask
// for every fluid cell and link before any timing (a wrong index would time another
// access pattern).
// With align > 1, each row's run starts at a slot congruent to its first x modulo align
// (padding slots before it), and a slice holds a multiple of align slots: cell (x, y, z)
// then sits at x modulo align as in a box whose rows are a multiple of align long, so the
// warps' accesses of the populations with c_x = 0 start on a sector (align = 32 B / the
// population's size) or a line (128 B), instead of anywhere. Whether the dense tube's
// rows that start anywhere are what keeps it below the box.
template <class Real, int block, int min_blocks>
void run_tube_dense(Box b, double peak, unsigned align = 1)
{
    std::vector<int> first_x(b.ny, 0), end_x(b.ny, 0), row_start(b.ny, 0);
    std::vector<unsigned> cell_xy;
    for (unsigned y = 0; y < b.ny; ++y) {
        for (unsigned x = 0; x < b.nx; ++x)
            if (in_tube(b, int(x), int(y))) {
                if (end_x[y] == 0)
                    first_x[y] = int(x);
                end_x[y] = int(x) + 1;
            }
        while (end_x[y] > 0 && cell_xy.size() % align != unsigned(first_x[y]) % align)
            cell_xy.push_back(padding_slot);
        row_start[y] = int(cell_xy.size());
        for (int x = first_x[y]; x < end_x[y]; ++x)
            cell_xy.push_back(unsigned(x) | unsigned(y) << 16);
    }
    while (cell_xy.size() % align != 0)
        cell_xy.push_back(padding_slot);
    std::size_t n_fluid = 0;
    for (const unsigned xy : cell_xy)
        n_fluid += xy != padding_slot;
    const DenseTube host{
        first_x.data(), end_x.data(), row_start.data(), cell_xy.data(), unsigned(cell_xy.size()),
        b.ny,           b.nz};
    for (unsigned i = 0; i < host.per_slice; ++i)
        for (int q = 0; q < 19 && cell_xy[i] != padding_slot; ++q) {
            const int x = int(cell_xy[i] & 0xffff) - cx(q), y = int(cell_xy[i] >> 16) - cy(q);
            const int j = dense_index(host, x, y);
            const bool fluid = in_tube(b, x, y);
            if (fluid != (j >= 0) || (fluid && cell_xy[unsigned(j)] != unsigned(x | y << 16))) {
                std::fprintf(stderr, "dense tube: wrong neighbour of cell %u, link %d\n", i, q);
                std::exit(1);
            }
        }
    int *first_d = to_device(first_x), *end_d = to_device(end_x), *start_d = to_device(row_start);
    unsigned* xy_d = to_device(cell_xy);
    const DenseTube tube{first_d, end_d, start_d, xy_d, host.per_slice, b.ny, b.nz};
    const size_t n = size_t(tube.per_slice) * b.nz;
    const unsigned blocks = unsigned((n + block - 1) / block);
    const float ms = time_two_buffers<Real>(n, [&](const Real* from, Real* to) {
        tube_dense_kernel<Real, block, min_blocks><<<blocks, block>>>(from, to, tube);
    });
    const std::string name = align > 1 ? "tube-d" + std::to_string(align * sizeof(Real)) + "B"
                                       : std::string("tube-dens");
    report(name.c_str(), sizeof(Real), b, block, min_blocks, ms, peak, double(n_fluid) * b.nz);
    for (void* p : std::initializer_list<void*>{first_d, end_d, start_d, xy_d})
        CHECK(cudaFree(p));
}

template <class Real>
void sweep(Box b, double peak)
{
    run<Real, true, 256, 1>("pull+BGK", b, peak);
    if (!profile_run) {
        run<Real, false, 256, 1>("pull", b, peak);
        run<Real, true, 64, 1>("pull+BGK", b, peak);
        run<Real, true, 128, 1>("pull+BGK", b, peak);
        run<Real, true, 512, 1>("pull+BGK", b, peak);
        run<Real, true, 256, sizeof(Real) == 4 ? 4 : 2>("pull+BGK", b, peak);
        run_in_place<Real, 128, 1>(b, peak);
        run_in_place<Real, 256, 1>(b, peak);
    }
    run_tube<Real, 0, 256, 1>(b, peak);
    run_tube<Real, 1, 256, 1>(b, peak);
    run_tube<Real, 2, 256, 1>(b, peak);
    run_tube_dense<Real, 256, 1>(b, peak);
    run_tube_dense<Real, 256, 1>(b, peak, 32 / sizeof(Real));
    run_tube_dense<Real, 256, 1>(b, peak, 128 / sizeof(Real));
}

} // namespace

int main(int argc, char** argv)
{
    profile_run = argc > 1 && std::string(argv[1]) == "--profile";
    cudaDeviceProp prop{};
    CHECK(cudaGetDeviceProperties(&prop, 0));
    const double peak = copy_rate();
    std::printf("%s, %d multiprocessors; device-to-device copy %.3e B/s (read + write)\n",
                prop.name, prop.multiProcessorCount, peak);
    for (Box b : {Box{80, 80, 320}, Box{320, 320, 640}}) {
        if (profile_run && b.nx > 80)
            break;
        sweep<float>(b, peak);
        sweep<double>(b, peak);
    }
}
