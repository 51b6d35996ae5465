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
/// Exact values are computed in integers (one gcd per value).
template <>
Exact casteljau_value<Exact>(std::vector<Exact> c, const Exact& t);
template <class T>
CoefficientSign coefficient_sign_of(const std::vector<T>& c);
template <class T>
std::pair<T, T> coefficient_range_of(const std::vector<T>& c);

}  // namespace regionmill::detail
