#pragma once
// A 3-vector of plain doubles for kernels that the compiler vectorises across loop iterations
// (one contact per SIMD lane). Eigen's Vector3d does its own 2 + 1 SIMD within one vector, and
// its intrinsics stop GCC from vectorising the loop around it.
namespace dem {

struct PlainVec3 {
  double x, y, z;

  double dot(const PlainVec3& o) const { return x * o.x + y * o.y + z * o.z; }
  double squaredNorm() const { return dot(*this); }
  PlainVec3& operator+=(const PlainVec3& o) { return *this = {x + o.x, y + o.y, z + o.z}; }
  PlainVec3& operator-=(const PlainVec3& o) { return *this = {x - o.x, y - o.y, z - o.z}; }
  PlainVec3& operator*=(double s) { return *this = {x * s, y * s, z * s}; }
};

inline PlainVec3 operator+(PlainVec3 a, const PlainVec3& b) { return a += b; }
inline PlainVec3 operator-(PlainVec3 a, const PlainVec3& b) { return a -= b; }
inline PlainVec3 operator*(PlainVec3 a, double s) { return a *= s; }
inline PlainVec3 operator*(double s, PlainVec3 a) { return a *= s; }

}  // namespace dem
