#pragma once
// Shared coefficient-sequence routines of Bernstein and Bernstein2 (instantiated
// in bernstein.cpp for double, Interval, Exact).
#include <utility>
#include <vector>

#include <regionmill/kernel/bernstein.h>

namespace regionmill::detail {

template <class T>
std::vector<T> binomial_row(int n);
template <class T>
std::pair<std::vector<T>, std::vector<T>> casteljau_split(std::vector<T> c, const T& t);
template <class T>
T casteljau_value(std::vector<T> c, const T& t);
/// Whether a split at t may take casteljau_halves: t is exactly 1/2 (a point interval),
/// T is double or Interval, and the sums of up to 2^degree coefficients stay finite.
template <class T>
bool halving_applies(const T& t, const std::vector<T>& c, int degree);
/// 2^-r for r = 0..1000, exact (one table per type, built once).
template <class T>
const std::vector<T>& halving_scales();
/// The split at t = 1/2 of the sequence w (destroyed) into left[k * stride] and
/// right[k * stride], by sums instead of averages: level r of the de Casteljau pass
/// holds 2^r times the averages, scaled back once per output by the exact 2^-r
/// (`scale` from halving_scales). A power of two commutes with rounding (outside the
/// subnormal range, where an interval result stays an enclosure), so the coefficients
/// equal casteljau_split's at one addition per step instead of two products and a sum:
/// the sign maps split numerators of degree up to (44, 76) this way millions of times.
template <class T>
void casteljau_halves(std::vector<T>& w, const std::vector<T>& scale, T* left, T* right,
                      std::size_t stride);
/// Interval values at a point t are computed in nested (Horner) form.
template <>
Interval casteljau_value<Interval>(std::vector<Interval> c, const Interval& t);
/// Exact values are computed in integers (one gcd per value).
template <>
Exact casteljau_value<Exact>(std::vector<Exact> c, const Exact& t);
template <class T>
CoefficientSign coefficient_sign_of(const std::vector<T>& c);
template <class T>
std::pair<T, T> coefficient_range_of(const std::vector<T>& c);

}  // namespace regionmill::detail
