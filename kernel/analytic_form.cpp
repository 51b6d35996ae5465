#include <regionmill/kernel/analytic_form.h>

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <regionmill/kernel/error.h>

namespace regionmill {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// An MPFR number of 256 bits.
class Big {
 public:
  Big() { mpfr_init2(x_, 256); }
  ~Big() { mpfr_clear(x_); }
  Big(const Big&) = delete;
  Big& operator=(const Big&) = delete;
  mpfr_ptr get() { return x_; }

 private:
  mpfr_t x_;
};

/// Doubles enclosing the 256-bit value x whose error is at most 2^-240 |x|: rounded
/// outwards after taking a margin of 2^-200 |x| off each side.
Enclosure outwards(Big& x) {
  Big margin, lo, hi;
  mpfr_abs(margin.get(), x.get(), MPFR_RNDU);
  mpfr_div_2ui(margin.get(), margin.get(), 200, MPFR_RNDU);
  mpfr_sub(lo.get(), x.get(), margin.get(), MPFR_RNDD);
  mpfr_add(hi.get(), x.get(), margin.get(), MPFR_RNDU);
  return {mpfr_get_d(lo.get(), MPFR_RNDD), mpfr_get_d(hi.get(), MPFR_RNDU)};
}

/// (2k + 1) pi / 2, where cos vanishes.
Enclosure half_odd_pi(long k) {
  Big x;
  mpfr_const_pi(x.get(), MPFR_RNDN);
  mpfr_mul_si(x.get(), x.get(), 2 * k + 1, MPFR_RNDN);
  mpfr_div_2ui(x.get(), x.get(), 1, MPFR_RNDN);
  return outwards(x);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ArgumentError("analytic form: " + what);
}

bool finite(const Vec3& p) {
  return p.allFinite();
}

void check_map(const ParameterMap& m, bool angle, const char* dir) {
  const std::string d = dir;
  if (!angle) {
    require(m.breaks.empty(), d + " is no angle: its map must be the identity");
    return;
  }
  require(m.breaks.size() >= 2, d + " is an angle: its map needs at least two breaks");
  for (std::size_t i = 0; i < m.breaks.size(); ++i) {
    require(std::isfinite(m.breaks[i]), d + ": break " + std::to_string(i) + " is not finite");
    if (i > 0)
      require(m.breaks[i] > m.breaks[i - 1],
              d + ": breaks must increase (break " + std::to_string(i) + ")");
  }
}

}  // namespace

const char* to_string(AnalyticKind k) {
  switch (k) {
    case AnalyticKind::Plane:
      return "plane";
    case AnalyticKind::Cylinder:
      return "cylinder";
    case AnalyticKind::Cone:
      return "cone";
    case AnalyticKind::Sphere:
      return "sphere";
    case AnalyticKind::Torus:
      return "torus";
  }
  return "plane";
}

AnalyticForm::AnalyticForm(AnalyticKind k, const Frame& f, double radius, double minor,
                           double angle, ParameterMap u, ParameterMap v)
    : kind_(k),
      frame_(f),
      radius_(radius),
      minor_(minor),
      angle_(angle),
      u_(std::move(u)),
      v_(std::move(v)) {
  require(finite(f.origin) && finite(f.x) && finite(f.y) && finite(f.z), "the frame is not finite");
  constexpr double tol = 1e-9;
  for (const Vec3* a : {&f.x, &f.y, &f.z})
    require(std::fabs(a->norm() - 1) <= tol, "the frame's axes must be unit vectors");
  require(std::fabs(f.x.dot(f.y)) <= tol && std::fabs(f.y.dot(f.z)) <= tol &&
              std::fabs(f.z.dot(f.x)) <= tol,
          "the frame's axes must be orthogonal");
  require(std::isfinite(radius) && std::isfinite(minor) && std::isfinite(angle),
          "radii and angle must be finite");
  const bool u_angle = k != AnalyticKind::Plane;
  const bool v_angle = k == AnalyticKind::Sphere || k == AnalyticKind::Torus;
  check_map(u_, u_angle, "u");
  check_map(v_, v_angle, "v");
  switch (k) {
    case AnalyticKind::Plane:
      require(radius == 0 && minor == 0 && angle == 0, "a plane has no radius or angle");
      break;
    case AnalyticKind::Cylinder:
    case AnalyticKind::Sphere:
      require(radius > 0 && minor == 0 && angle == 0, "the radius must be positive");
      break;
    case AnalyticKind::Cone:
      require(radius >= 0 && minor == 0, "a cone's radius must be >= 0");
      require(angle != 0 && std::fabs(angle) < 0.5 * kPi,
              "a cone's semi-angle must be in (-pi/2, pi/2) and not 0");
      break;
    case AnalyticKind::Torus:
      require(radius > 0 && minor > 0 && angle == 0, "a torus's radii must be positive");
      break;
  }
}

AnalyticForm AnalyticForm::plane(const Frame& f, ParameterMap u, ParameterMap v) {
  return AnalyticForm(AnalyticKind::Plane, f, 0, 0, 0, std::move(u), std::move(v));
}
AnalyticForm AnalyticForm::cylinder(const Frame& f, double r, ParameterMap u, ParameterMap v) {
  return AnalyticForm(AnalyticKind::Cylinder, f, r, 0, 0, std::move(u), std::move(v));
}
AnalyticForm AnalyticForm::cone(const Frame& f, double r, double w, ParameterMap u,
                                ParameterMap v) {
  return AnalyticForm(AnalyticKind::Cone, f, r, 0, w, std::move(u), std::move(v));
}
AnalyticForm AnalyticForm::sphere(const Frame& f, double r, ParameterMap u, ParameterMap v) {
  return AnalyticForm(AnalyticKind::Sphere, f, r, 0, 0, std::move(u), std::move(v));
}
AnalyticForm AnalyticForm::torus(const Frame& f, double R, double r, ParameterMap u,
                                 ParameterMap v) {
  return AnalyticForm(AnalyticKind::Torus, f, R, r, 0, std::move(u), std::move(v));
}

Vec3 AnalyticForm::evaluate_source(double a, double b) const {
  const Frame& f = frame_;
  const Vec3 radial = std::cos(a) * f.x + std::sin(a) * f.y;
  switch (kind_) {
    case AnalyticKind::Plane:
      return f.origin + a * f.x + b * f.y;
    case AnalyticKind::Cylinder:
      return f.origin + radius_ * radial + b * f.z;
    case AnalyticKind::Cone:
      return f.origin + (radius_ + b * std::sin(angle_)) * radial + b * std::cos(angle_) * f.z;
    case AnalyticKind::Sphere:
      return f.origin + radius_ * std::cos(b) * radial + radius_ * std::sin(b) * f.z;
    case AnalyticKind::Torus:
      return f.origin + (radius_ + minor_ * std::cos(b)) * radial + minor_ * std::sin(b) * f.z;
  }
  return f.origin;
}

Vec3 AnalyticForm::evaluate(double u, double v) const {
  return evaluate_source(u_.to_occt(u), v_.to_occt(v));
}

std::vector<Enclosure> AnalyticForm::parabolic_lines(double v0, double v1) const {
  std::vector<Enclosure> out;
  if (kind_ != AnalyticKind::Torus || !(radius_ > minor_)) return out;
  // cos b = 0 at b = (2k + 1) pi / 2; every k whose line may be near [v0, v1] (the
  // source range by the double map, widened by a period).
  const double a0 = v_.to_occt(v0), a1 = v_.to_occt(v1);
  const long k0 = static_cast<long>(std::floor((a0 - 0.5 * kPi) / kPi)) - 2;
  const long k1 = static_cast<long>(std::ceil((a1 - 0.5 * kPi) / kPi)) + 2;
  for (long k = k0; k <= k1; ++k) {
    const Enclosure b = half_odd_pi(k);
    const Enclosure e = v_.to_model_enclosure(b.lo, b.hi);
    if (e.meets(v0, v1)) out.push_back(e);
  }
  return out;
}

std::vector<Enclosure> AnalyticForm::singular_lines(double v0, double v1) const {
  std::vector<Enclosure> out;
  std::vector<Enclosure> source;
  if (kind_ == AnalyticKind::Sphere) {
    source = {half_odd_pi(-1), half_odd_pi(0)};  // the poles b = -pi/2, pi/2
  } else if (kind_ == AnalyticKind::Cone) {
    // The apex: b = -r / sin w.
    Big s, b;
    mpfr_set_d(s.get(), angle_, MPFR_RNDN);
    mpfr_sin(s.get(), s.get(), MPFR_RNDN);
    mpfr_set_d(b.get(), -radius_, MPFR_RNDN);
    mpfr_div(b.get(), b.get(), s.get(), MPFR_RNDN);
    source = {outwards(b)};
  }
  for (const Enclosure& b : source) {
    const Enclosure e = v_.to_model_enclosure(b.lo, b.hi);
    if (e.meets(v0, v1)) out.push_back(e);
  }
  return out;
}

int AnalyticForm::gauss_sign(double v0, double v1) const {
  // The open interval (v0, v1), or the point v0 when v0 == v1.
  auto meets = [&](const Enclosure& e) {
    return v0 == v1 ? e.contains(v0) : (e.lo < v1 && e.hi > v0);
  };
  for (const Enclosure& e : singular_lines(v0, v1))
    if (meets(e)) return 2;
  switch (kind_) {
    case AnalyticKind::Plane:
    case AnalyticKind::Cylinder:
    case AnalyticKind::Cone:
      return 0;  // developable (ruled, with a fixed point or direction on every ruling)
    case AnalyticKind::Sphere:
      return 1;  // K = 1 / r^2
    case AnalyticKind::Torus:
      break;
  }
  // K = cos b / (r (R + r cos b)); R > r keeps the denominator positive, so K has the
  // sign of cos b: (-1)^k between the lines k - 1 and k, b in ((2k - 1) pi / 2, (2k + 1) pi / 2).
  if (!(radius_ > minor_)) return 2;
  const double a0 = v_.to_occt(v0), a1 = v_.to_occt(v1);
  const long k0 = static_cast<long>(std::floor((a0 - 0.5 * kPi) / kPi)) - 2;
  const long k1 = static_cast<long>(std::ceil((a1 - 0.5 * kPi) / kPi)) + 2;
  Enclosure below{-INFINITY, -INFINITY};
  for (long k = k0; k <= k1; ++k) {
    const Enclosure b = half_odd_pi(k);
    const Enclosure e = v_.to_model_enclosure(b.lo, b.hi);
    if (meets(e)) return 2;
    if (e.lo >= v1) {
      // The first line above; the one below must be below v0 (it was enumerated).
      if (k == k0 || !(below.hi <= v0)) return 2;
      return k % 2 == 0 ? 1 : -1;
    }
    below = e;
  }
  return 2;
}

}  // namespace regionmill
