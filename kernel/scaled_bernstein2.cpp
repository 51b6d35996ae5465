#include <regionmill/kernel/scaled_bernstein2.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <regionmill/kernel/error.h>

namespace regionmill {

namespace {

constexpr int kLimbBits = GMP_NUMB_BITS;

mpz_class binomial_z(int n, int k) {
  mpz_class z;
  mpz_bin_uiui(z.get_mpz_t(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
  return z;
}

std::size_t bit_length(std::size_t x) {
  std::size_t b = 0;
  while (x) {
    ++b;
    x >>= 1;
  }
  return b;
}

/// Coefficient (i, j) of a degree (m, n) array at Kronecker index i * stride + j, packed
/// at bits [index * b, index * b + bits): |a| < 2^b, so the ranges are disjoint and
/// the packing is a plain copy of limbs (no carries). Positive and negative coefficients
/// go to separate integers; the packed value is pos - neg.
void pack(const ScaledBernstein2& p, std::size_t stride, std::size_t b, mpz_class& out) {
  const std::size_t count =
      static_cast<std::size_t>(p.degree_u()) * stride + static_cast<std::size_t>(p.degree_v()) + 1;
  const std::size_t limbs = (count * b + kLimbBits - 1) / kLimbBits + 1;
  mpz_class parts[2];
  mp_limb_t* dst[2];
  for (int s = 0; s < 2; ++s) {
    dst[s] = mpz_limbs_write(parts[s].get_mpz_t(), static_cast<mp_size_t>(limbs));
    std::memset(dst[s], 0, limbs * sizeof(mp_limb_t));
  }
  std::vector<mp_limb_t> tmp;
  for (int i = 0; i <= p.degree_u(); ++i)
    for (int j = 0; j <= p.degree_v(); ++j) {
      mpz_srcptr z = p(i, j).get_mpz_t();
      const int sg = mpz_sgn(z);
      if (sg == 0) continue;
      const std::size_t n = mpz_size(z);
      const std::size_t pos = (static_cast<std::size_t>(i) * stride + j) * b;
      const std::size_t off = pos / kLimbBits, sh = pos % kLimbBits;
      mp_limb_t* d = dst[sg > 0 ? 0 : 1] + off;
      const mp_limb_t* src = mpz_limbs_read(z);
      if (sh == 0) {
        for (std::size_t k = 0; k < n; ++k) d[k] |= src[k];
      } else {
        tmp.resize(n);
        const mp_limb_t hi =
            mpn_lshift(tmp.data(), src, static_cast<mp_size_t>(n), static_cast<unsigned>(sh));
        for (std::size_t k = 0; k < n; ++k) d[k] |= tmp[k];
        d[n] |= hi;
      }
    }
  for (int s = 0; s < 2; ++s) mpz_limbs_finish(parts[s].get_mpz_t(), static_cast<mp_size_t>(limbs));
  out = parts[0] - parts[1];
}

/// Bits [pos, pos + len) of the limb array (size sz) as a non-negative integer.
void extract_bits(const mp_limb_t* limbs, std::size_t sz, std::size_t pos, std::size_t len,
                  mpz_t out) {
  const std::size_t start = pos / kLimbBits, sh = pos % kLimbBits;
  if (start >= sz) {
    mpz_set_ui(out, 0);
    return;
  }
  const std::size_t need = (sh + len + kLimbBits - 1) / kLimbBits;
  const std::size_t avail = std::min(need, sz - start);
  const std::size_t outn = (len + kLimbBits - 1) / kLimbBits;
  const std::size_t room = std::max(avail, outn);
  mp_limb_t* o = mpz_limbs_write(out, static_cast<mp_size_t>(room));
  if (sh == 0)
    std::memcpy(o, limbs + start, avail * sizeof(mp_limb_t));
  else
    mpn_rshift(o, limbs + start, static_cast<mp_size_t>(avail), static_cast<unsigned>(sh));
  for (std::size_t k = avail; k < room; ++k) o[k] = 0;
  if (len % kLimbBits) o[outn - 1] &= (mp_limb_t(1) << (len % kLimbBits)) - 1;
  mpz_limbs_finish(out, static_cast<mp_size_t>(outn));
}

/// The balanced base-2^b digits of v (|digit| < 2^(b-1)) into a degree (m, n) array of
/// Kronecker stride `stride`.
ScaledBernstein2 unpack(const mpz_class& v, int m, int n, std::size_t stride, std::size_t b) {
  ScaledBernstein2 out(m, n);
  const bool negative = sgn(v) < 0;
  const mpz_class mag = abs(v);
  const mp_limb_t* limbs = mpz_limbs_read(mag.get_mpz_t());
  const std::size_t sz = mpz_size(mag.get_mpz_t());
  mpz_class half, full;
  mpz_ui_pow_ui(half.get_mpz_t(), 2, static_cast<unsigned long>(b - 1));
  full = half * 2;
  const std::size_t count = static_cast<std::size_t>(m) * stride + static_cast<std::size_t>(n) + 1;
  mpz_class d;
  bool carry = false;
  for (std::size_t k = 0; k < count; ++k) {
    extract_bits(limbs, sz, k * b, b, d.get_mpz_t());
    if (carry) d += 1;
    carry = d >= half;
    if (carry) d -= full;
    const std::size_t i = k / stride, j = k % stride;
    if (j > static_cast<std::size_t>(n)) {
      // Indices between rows are never written by a convolution of arrays of this shape.
      if (sgn(d) != 0) throw std::logic_error("Kronecker unpacking: digit between rows");
      continue;
    }
    if (negative) d = -d;
    out(static_cast<int>(i), static_cast<int>(j)) = d;
  }
  // The bound on b makes the representation exact: nothing may be left over.
  if (carry || mag >> (count * b) != 0)
    throw std::logic_error("Kronecker unpacking: digits exceed their bound");
  return out;
}

ScaledBernstein2 ones(int r, int s) {
  ScaledBernstein2 o(r, s);
  for (int i = 0; i <= r; ++i)
    for (int j = 0; j <= s; ++j) o(i, j) = binomial_z(r, i) * binomial_z(s, j);
  return o;
}

ScaledBernstein2 add(const ScaledBernstein2& a, const ScaledBernstein2& b, bool subtract) {
  const int m = std::max(a.degree_u(), b.degree_u()), n = std::max(a.degree_v(), b.degree_v());
  const ScaledBernstein2 ea = a.elevate(m, n), eb = b.elevate(m, n);
  std::vector<mpz_class> c(ea.coefficients());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (subtract)
      c[k] -= eb.coefficients()[k];
    else
      c[k] += eb.coefficients()[k];
  }
  return ScaledBernstein2(m, n, std::move(c));
}

}  // namespace

ScaledBernstein2::ScaledBernstein2(int m, int n) : m_(m), n_(n) {
  if (m < 0 || n < 0) throw ArgumentError("ScaledBernstein2: negative degree");
  a_.assign(static_cast<std::size_t>((m + 1) * (n + 1)), mpz_class(0));
}

ScaledBernstein2::ScaledBernstein2(int m, int n, std::vector<mpz_class> a)
    : m_(m), n_(n), a_(std::move(a)) {
  if (m < 0 || n < 0) throw ArgumentError("ScaledBernstein2: negative degree");
  if (a_.size() != static_cast<std::size_t>((m + 1) * (n + 1)))
    throw ArgumentError("ScaledBernstein2: coefficient count does not match the degrees");
}

ScaledBernstein2 ScaledBernstein2::derivative_u() const {
  if (m_ == 0) return ScaledBernstein2(0, n_);
  ScaledBernstein2 d(m_ - 1, n_);
  for (int i = 0; i < m_; ++i)
    for (int j = 0; j <= n_; ++j) {
      mpz_ptr r = d(i, j).get_mpz_t();
      mpz_mul_ui(r, a_[idx(i + 1, j)].get_mpz_t(), static_cast<unsigned long>(i + 1));
      mpz_submul_ui(r, a_[idx(i, j)].get_mpz_t(), static_cast<unsigned long>(m_ - i));
    }
  return d;
}

ScaledBernstein2 ScaledBernstein2::derivative_v() const {
  if (n_ == 0) return ScaledBernstein2(m_, 0);
  ScaledBernstein2 d(m_, n_ - 1);
  for (int i = 0; i <= m_; ++i)
    for (int j = 0; j < n_; ++j) {
      mpz_ptr r = d(i, j).get_mpz_t();
      mpz_mul_ui(r, a_[idx(i, j + 1)].get_mpz_t(), static_cast<unsigned long>(j + 1));
      mpz_submul_ui(r, a_[idx(i, j)].get_mpz_t(), static_cast<unsigned long>(n_ - j));
    }
  return d;
}

ScaledBernstein2 ScaledBernstein2::elevate(int m, int n) const {
  if (m < m_ || n < n_)
    throw ArgumentError("ScaledBernstein2::elevate: target degree below degree");
  if (m == m_ && n == n_) return *this;
  // 1 = sum C(r, i) C(s, j) s^i (1-s)^(r-i) t^j (1-t)^(s-j) in the scaled basis.
  return multiply_naive(*this, ones(m - m_, n - n_));
}

std::size_t ScaledBernstein2::max_bits() const {
  std::size_t b = 0;
  for (const mpz_class& x : a_)
    if (sgn(x) != 0) b = std::max(b, mpz_sizeinbase(x.get_mpz_t(), 2));
  return b;
}

Bernstein2<Exact> ScaledBernstein2::to_bernstein(long* exponent) const {
  const std::size_t bits = max_bits();
  // |a_ij| < 2^bits and the binomials are >= 1: every quotient is below 2 in magnitude.
  const unsigned long e = bits > 0 ? static_cast<unsigned long>(bits - 1) : 0;
  if (exponent) *exponent = static_cast<long>(e);
  std::vector<mpz_class> bm(static_cast<std::size_t>(m_ + 1)), bn(static_cast<std::size_t>(n_ + 1));
  for (int i = 0; i <= m_; ++i) bm[static_cast<std::size_t>(i)] = binomial_z(m_, i);
  for (int j = 0; j <= n_; ++j) bn[static_cast<std::size_t>(j)] = binomial_z(n_, j);
  std::vector<Exact> c(a_.size());
  mpz_class num, den, g;
  for (int i = 0; i <= m_; ++i)
    for (int j = 0; j <= n_; ++j) {
      const mpz_class& a = a_[idx(i, j)];
      if (sgn(a) == 0) continue;  // Exact() is 0
      // a / (binom 2^e) in lowest terms: divide by g = gcd(a, binom) (binom is small, so
      // this gcd is one division of a); then a/g and binom/g are coprime and any common
      // factor left with 2^e is a power of two.
      const mpz_class binom = bm[static_cast<std::size_t>(i)] * bn[static_cast<std::size_t>(j)];
      mpz_gcd(g.get_mpz_t(), a.get_mpz_t(), binom.get_mpz_t());
      mpz_divexact(num.get_mpz_t(), a.get_mpz_t(), g.get_mpz_t());
      mpz_divexact(den.get_mpz_t(), binom.get_mpz_t(), g.get_mpz_t());
      unsigned long twos = e;
      if (mpz_odd_p(den.get_mpz_t())) {
        const unsigned long tz = mpz_scan1(num.get_mpz_t(), 0);
        const unsigned long common = std::min(tz, e);
        mpz_tdiv_q_2exp(num.get_mpz_t(), num.get_mpz_t(), common);
        twos = e - common;
      }
      mpz_mul_2exp(den.get_mpz_t(), den.get_mpz_t(), twos);
      Exact q;
      mpz_swap(mpq_numref(q.mpq()), num.get_mpz_t());
      mpz_swap(mpq_denref(q.mpq()), den.get_mpz_t());
      c[idx(i, j)] = std::move(q);
    }
  return Bernstein2<Exact>(m_, n_, std::move(c));
}

ScaledBernstein2 operator+(const ScaledBernstein2& a, const ScaledBernstein2& b) {
  return add(a, b, false);
}

ScaledBernstein2 operator-(const ScaledBernstein2& a, const ScaledBernstein2& b) {
  return add(a, b, true);
}

ScaledBernstein2 operator*(const ScaledBernstein2& a, const ScaledBernstein2& b) {
  return sum_of_products({{&a, &b, 1}});
}

ScaledBernstein2 sum_of_products(const std::vector<ScaledProduct>& terms) {
  if (terms.empty()) throw ArgumentError("sum_of_products: no terms");
  int m = 0, n = 0;
  for (const ScaledProduct& t : terms) {
    if (t.sign != 1 && t.sign != -1) throw ArgumentError("sum_of_products: sign not +-1");
    m = std::max(m, t.a->degree_u() + t.b->degree_u());
    n = std::max(n, t.a->degree_v() + t.b->degree_v());
  }
  // Lower-degree terms: their first factor elevated so that every product has degree (m, n).
  std::vector<ScaledBernstein2> elevated;
  elevated.reserve(terms.size());
  std::vector<const ScaledBernstein2*> first(terms.size());
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const ScaledProduct& t = terms[k];
    const int dm = m - t.a->degree_u() - t.b->degree_u(),
              dn = n - t.a->degree_v() - t.b->degree_v();
    if (dm == 0 && dn == 0) {
      first[k] = t.a;
    } else {
      elevated.push_back(t.a->elevate(t.a->degree_u() + dm, t.a->degree_v() + dn));
      first[k] = &elevated.back();
    }
  }
  // |coefficient of a_k b_k| <= (terms of the convolution) 2^(bits a + bits b); the sum
  // over the products adds log2(#products). One more bit for the sign of a digit.
  std::size_t b = 0;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const ScaledBernstein2& x = *first[k];
    const ScaledBernstein2& y = *terms[k].b;
    const std::size_t conv = static_cast<std::size_t>(std::min(x.degree_u(), y.degree_u()) + 1) *
                             static_cast<std::size_t>(std::min(x.degree_v(), y.degree_v()) + 1);
    b = std::max(b, x.max_bits() + y.max_bits() + bit_length(conv));
  }
  b += bit_length(terms.size()) + 1;
  const std::size_t stride = static_cast<std::size_t>(n) + 1;
  mpz_class acc, pa, pb, prod;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    pack(*first[k], stride, b, pa);
    if (first[k] == terms[k].b) {
      mpz_mul(prod.get_mpz_t(), pa.get_mpz_t(), pa.get_mpz_t());  // GMP squares faster
    } else {
      pack(*terms[k].b, stride, b, pb);
      mpz_mul(prod.get_mpz_t(), pa.get_mpz_t(), pb.get_mpz_t());
    }
    if (terms[k].sign > 0)
      acc += prod;
    else
      acc -= prod;
  }
  return unpack(acc, m, n, stride, b);
}

ScaledBernstein2 multiply_naive(const ScaledBernstein2& a, const ScaledBernstein2& b) {
  ScaledBernstein2 h(a.degree_u() + b.degree_u(), a.degree_v() + b.degree_v());
  for (int i = 0; i <= a.degree_u(); ++i)
    for (int j = 0; j <= a.degree_v(); ++j) {
      mpz_srcptr x = a(i, j).get_mpz_t();
      if (mpz_sgn(x) == 0) continue;
      for (int k = 0; k <= b.degree_u(); ++k)
        for (int l = 0; l <= b.degree_v(); ++l)
          mpz_addmul(h(i + k, j + l).get_mpz_t(), x, b(k, l).get_mpz_t());
    }
  return h;
}

}  // namespace regionmill
