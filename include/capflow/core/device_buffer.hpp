#pragma once
/// DeviceBuffer<T>: an owning, move-only array in the backend's memory.
///
/// Kernels never see the buffer itself: they take the raw pointer (view) by value,
/// so a device lambda never captures an owning object.

#include "capflow/core/device_memory.hpp"

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

namespace capflow {

template <class T>
class DeviceBuffer {
    static_assert(std::is_trivially_copyable_v<T>, "DeviceBuffer holds trivially copyable data");

public:
    DeviceBuffer() = default;
    explicit DeviceBuffer(std::size_t n_elements)
        : m_data(static_cast<T*>(memory::allocate(n_elements * sizeof(T)))), m_size(n_elements)
    {
    }
    explicit DeviceBuffer(const std::vector<T>& host) : DeviceBuffer(host.size())
    {
        copy_from_host(host);
    }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    DeviceBuffer(DeviceBuffer&& other) noexcept
        : m_data(std::exchange(other.m_data, nullptr)), m_size(std::exchange(other.m_size, 0))
    {
    }
    DeviceBuffer& operator=(DeviceBuffer&& other) noexcept
    {
        if (this != &other) {
            memory::release(m_data);
            m_data = std::exchange(other.m_data, nullptr);
            m_size = std::exchange(other.m_size, 0);
        }
        return *this;
    }
    ~DeviceBuffer() { memory::release(m_data); }

    T* data() { return m_data; }
    const T* data() const { return m_data; }
    std::size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }

    void copy_from_host(const std::vector<T>& host, std::size_t offset = 0)
    {
        memory::copy_to_device(m_data + offset, host.data(), host.size() * sizeof(T));
    }
    void copy_to_host(std::vector<T>& host) const
    {
        host.resize(m_size);
        memory::copy_to_host(host.data(), m_data, m_size * sizeof(T));
    }
    std::vector<T> to_host() const
    {
        std::vector<T> host;
        copy_to_host(host);
        return host;
    }
    void copy_from(const DeviceBuffer& other)
    {
        memory::copy_on_device(m_data, other.m_data, m_size * sizeof(T));
    }

private:
    T* m_data = nullptr;
    std::size_t m_size = 0;
};

} // namespace capflow
