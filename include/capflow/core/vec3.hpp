#pragma once
/// A 3-vector of doubles for the membrane and the coupling, usable on host and device.

#include "capflow/core/config.hpp"

#include <cmath>

namespace capflow {

struct Vec3 {
    double x = 0, y = 0, z = 0;

    CAPFLOW_HD Vec3& operator+=(const Vec3& b)
    {
        x += b.x;
        y += b.y;
        z += b.z;
        return *this;
    }
    CAPFLOW_HD Vec3& operator-=(const Vec3& b)
    {
        x -= b.x;
        y -= b.y;
        z -= b.z;
        return *this;
    }
    CAPFLOW_HD Vec3& operator*=(double s)
    {
        x *= s;
        y *= s;
        z *= s;
        return *this;
    }
};

CAPFLOW_HD inline Vec3 operator+(Vec3 a, const Vec3& b)
{
    return a += b;
}
CAPFLOW_HD inline Vec3 operator-(Vec3 a, const Vec3& b)
{
    return a -= b;
}
CAPFLOW_HD inline Vec3 operator-(const Vec3& a)
{
    return {-a.x, -a.y, -a.z};
}
CAPFLOW_HD inline Vec3 operator*(double s, Vec3 a)
{
    return a *= s;
}
CAPFLOW_HD inline Vec3 operator*(Vec3 a, double s)
{
    return a *= s;
}
CAPFLOW_HD inline double dot(const Vec3& a, const Vec3& b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
CAPFLOW_HD inline Vec3 cross(const Vec3& a, const Vec3& b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
CAPFLOW_HD inline double norm(const Vec3& a)
{
    return std::sqrt(dot(a, a));
}

} // namespace capflow
