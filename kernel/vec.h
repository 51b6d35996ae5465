#pragma once
// Small fixed-size vectors: Eigen for doubles in value types; std::array for the
// generic number types of the certified paths.
#include <Eigen/Dense>
#include <array>

namespace regionmill {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;

template <class T>
using Arr3 = std::array<T, 3>;
template <class T>
using Arr4 = std::array<T, 4>;

template <class T>
Arr3<T> cross(const Arr3<T>& a, const Arr3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
T dot(const Arr3<T>& a, const Arr3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
T dot(const Arr4<T>& a, const Arr4<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

}  // namespace regionmill
