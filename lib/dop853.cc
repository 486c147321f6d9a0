// DOP853 (Hairer, Norsett & Wanner, "Solving Ordinary Differential Equations I", 2nd ed.,
// Sec. II.10): the explicit Runge-Kutta pair of order 8 with the 5th- and 3rd-order error
// estimators and the 7th-order continuous extension, plus event location (D11).
#include "sailtraj/lib/dop853.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sailtraj {
namespace {

// --- DOP853 coefficients (Hairer's published tableau) ---------------------------------
// Nodes c_i.
constexpr double c2 = 0.526001519587677318785587544488e-01;
constexpr double c3 = 0.789002279381515978178381316732e-01;
constexpr double c4 = 0.118350341907227396726757197510e+00;
constexpr double c5 = 0.281649658092772603273242802490e+00;
constexpr double c6 = 0.333333333333333333333333333333e+00;
constexpr double c7 = 0.25e+00;
constexpr double c8 = 0.307692307692307692307692307692e+00;
constexpr double c9 = 0.651282051282051282051282051282e+00;
constexpr double c10 = 0.6e+00;
constexpr double c11 = 0.857142857142857142857142857142e+00;
constexpr double c14 = 0.1e+00;
constexpr double c15 = 0.2e+00;
constexpr double c16 = 0.777777777777777777777777777778e+00;

// 8th-order weights b_i (b2..b5 = 0).
constexpr double b1 = 5.42937341165687622380535766363e-2;
constexpr double b6 = 4.45031289275240888144113950566e0;
constexpr double b7 = 1.89151789931450038304281599044e0;
constexpr double b8 = -5.8012039600105847814672114227e0;
constexpr double b9 = 3.1116436695781989440891606237e-1;
constexpr double b10 = -1.52160949662516078556178806805e-1;
constexpr double b11 = 2.01365400804030348374776537501e-1;
constexpr double b12 = 4.47106157277725905176885569043e-2;

// 3rd-order error estimator weights.
constexpr double bhh1 = 0.244094488188976377952755905512e+00;
constexpr double bhh2 = 0.733846688281611857341361741547e+00;
constexpr double bhh3 = 0.220588235294117647058823529412e-01;

// 5th-order error estimator weights.
constexpr double er1 = 0.1312004499419488073250102996e-01;
constexpr double er6 = -0.1225156446376204440720569753e+01;
constexpr double er7 = -0.4957589496572501915214079952e+00;
constexpr double er8 = 0.1664377182454986536961530415e+01;
constexpr double er9 = -0.3503288487499736816886487290e+00;
constexpr double er10 = 0.3341791187130174790297318841e+00;
constexpr double er11 = 0.8192320648511571246570742613e-01;
constexpr double er12 = -0.2235530786388629525884427845e-01;

// Runge-Kutta matrix a_ij.
constexpr double a21 = 5.26001519587677318785587544488e-2;
constexpr double a31 = 1.97250569845378994544595329183e-2;
constexpr double a32 = 5.91751709536136983633785987549e-2;
constexpr double a41 = 2.95875854768068491816892993775e-2;
constexpr double a43 = 8.87627564304205475450678981324e-2;
constexpr double a51 = 2.41365134159266685502369798665e-1;
constexpr double a53 = -8.84549479328286085344864962717e-1;
constexpr double a54 = 9.24834003261792003115737966543e-1;
constexpr double a61 = 3.7037037037037037037037037037e-2;
constexpr double a64 = 1.70828608729473871279604482173e-1;
constexpr double a65 = 1.25467687566822425016691814123e-1;
constexpr double a71 = 3.7109375e-2;
constexpr double a74 = 1.70252211019544039314978060272e-1;
constexpr double a75 = 6.02165389804559606850219397283e-2;
constexpr double a76 = -1.7578125e-2;
constexpr double a81 = 3.70920001185047927108779319836e-2;
constexpr double a84 = 1.70383925712239993810214054705e-1;
constexpr double a85 = 1.07262030446373284651809199168e-1;
constexpr double a86 = -1.53194377486244017527936158236e-2;
constexpr double a87 = 8.27378916381402288758473766002e-3;
constexpr double a91 = 6.24110958716075717114429577812e-1;
constexpr double a94 = -3.36089262944694129406857109825e0;
constexpr double a95 = -8.68219346841726006818189891453e-1;
constexpr double a96 = 2.75920996994467083049415600797e1;
constexpr double a97 = 2.01540675504778934086186788979e1;
constexpr double a98 = -4.34898841810699588477366255144e1;
constexpr double a101 = 4.77662536438264365890433908527e-1;
constexpr double a104 = -2.48811461997166764192642586468e0;
constexpr double a105 = -5.90290826836842996371446475743e-1;
constexpr double a106 = 2.12300514481811942347288949897e1;
constexpr double a107 = 1.52792336328824235832596922938e1;
constexpr double a108 = -3.32882109689848629194453265587e1;
constexpr double a109 = -2.03312017085086261358222928593e-2;
constexpr double a111 = -9.3714243008598732571704021658e-1;
constexpr double a114 = 5.18637242884406370830023853209e0;
constexpr double a115 = 1.09143734899672957818500254654e0;
constexpr double a116 = -8.14978701074692612513997267357e0;
constexpr double a117 = -1.85200656599969598641566180701e1;
constexpr double a118 = 2.27394870993505042818970056734e1;
constexpr double a119 = 2.49360555267965238987089396762e0;
constexpr double a1110 = -3.0467644718982195003823669022e0;
constexpr double a121 = 2.27331014751653820792359768449e0;
constexpr double a124 = -1.05344954667372501984066689879e1;
constexpr double a125 = -2.00087205822486249909675718444e0;
constexpr double a126 = -1.79589318631187989172765950534e1;
constexpr double a127 = 2.79488845294199600508499808837e1;
constexpr double a128 = -2.85899827713502369474065508674e0;
constexpr double a129 = -8.87285693353062954433549289258e0;
constexpr double a1210 = 1.23605671757943030647266201528e1;
constexpr double a1211 = 6.43392746015763530355970484046e-1;

// Extra stages 14-16 of the continuous extension.
constexpr double a141 = 5.61675022830479523392909219681e-2;
constexpr double a147 = 2.53500210216624811088794765333e-1;
constexpr double a148 = -2.46239037470802489917441475441e-1;
constexpr double a149 = -1.24191423263816360469010140626e-1;
constexpr double a1410 = 1.5329179827876569731206322685e-1;
constexpr double a1411 = 8.20105229563468988491666602057e-3;
constexpr double a1412 = 7.56789766054569976138603589584e-3;
constexpr double a1413 = -8.298e-3;
constexpr double a151 = 3.18346481635021405060768473261e-2;
constexpr double a156 = 2.83009096723667755288322961402e-2;
constexpr double a157 = 5.35419883074385676223797384372e-2;
constexpr double a158 = -5.49237485713909884646569340306e-2;
constexpr double a1511 = -1.08347328697249322858509316994e-4;
constexpr double a1512 = 3.82571090835658412954920192323e-4;
constexpr double a1513 = -3.40465008687404560802977114492e-4;
constexpr double a1514 = 1.41312443674632500278074618366e-1;
constexpr double a161 = -4.28896301583791923408573538692e-1;
constexpr double a166 = -4.69762141536116384314449447206e0;
constexpr double a167 = 7.68342119606259904184240953878e0;
constexpr double a168 = 4.06898981839711007970213554331e0;
constexpr double a169 = 3.56727187455281109270669543021e-1;
constexpr double a1613 = -1.39902416515901462129418009734e-3;
constexpr double a1614 = 2.9475147891527723389556272149e0;
constexpr double a1615 = -9.15095847217987001081870187138e0;

// Dense-output weights d_ij (rows 4-7 of the continuous extension).
constexpr double d41 = -0.84289382761090128651353491142e+01;
constexpr double d46 = 0.56671495351937776962531783590e+00;
constexpr double d47 = -0.30689499459498916912797304727e+01;
constexpr double d48 = 0.23846676565120698287728149680e+01;
constexpr double d49 = 0.21170345824450282767155149946e+01;
constexpr double d410 = -0.87139158377797299206789907490e+00;
constexpr double d411 = 0.22404374302607882758541771650e+01;
constexpr double d412 = 0.63157877876946881815570249290e+00;
constexpr double d413 = -0.88990336451333310820698117400e-01;
constexpr double d414 = 0.18148505520854727256656404962e+02;
constexpr double d415 = -0.91946323924783554000451984436e+01;
constexpr double d416 = -0.44360363875948939664310572000e+01;
constexpr double d51 = 0.10427508642579134603413151009e+02;
constexpr double d56 = 0.24228349177525818288430175319e+03;
constexpr double d57 = 0.16520045171727028198505394887e+03;
constexpr double d58 = -0.37454675472269020279518312152e+03;
constexpr double d59 = -0.22113666853125306036270938578e+02;
constexpr double d510 = 0.77334326684722638389603898808e+01;
constexpr double d511 = -0.30674084731089398182061213626e+02;
constexpr double d512 = -0.93321305264302278729567221706e+01;
constexpr double d513 = 0.15697238121770843886131091075e+02;
constexpr double d514 = -0.31139403219565177677282850411e+02;
constexpr double d515 = -0.93529243588444783865713862664e+01;
constexpr double d516 = 0.35816841486394083752465898540e+02;
constexpr double d61 = 0.19985053242002433820987653617e+02;
constexpr double d66 = -0.38703730874935176555105901742e+03;
constexpr double d67 = -0.18917813819516756882830838328e+03;
constexpr double d68 = 0.52780815920542364900561016686e+03;
constexpr double d69 = -0.11573902539959630126141871134e+02;
constexpr double d610 = 0.68812326946963000169666922661e+01;
constexpr double d611 = -0.10006050966910838403183860980e+01;
constexpr double d612 = 0.77771377980534432092869265740e+00;
constexpr double d613 = -0.27782057523535084065932004339e+01;
constexpr double d614 = -0.60196695231264120758267380846e+02;
constexpr double d615 = 0.84320405506677161018159903784e+02;
constexpr double d616 = 0.11992291136182789328035130030e+02;
constexpr double d71 = -0.25693933462703749003312586129e+02;
constexpr double d76 = -0.15418974869023643374053993627e+03;
constexpr double d77 = -0.23152937917604549567536039109e+03;
constexpr double d78 = 0.35763911791061412378285349910e+03;
constexpr double d79 = 0.93405324183624310003907691704e+02;
constexpr double d710 = -0.37458323136451633156875139351e+02;
constexpr double d711 = 0.10409964950896230045147246184e+03;
constexpr double d712 = 0.29840293426660503123344363579e+02;
constexpr double d713 = -0.43533456590011143754432175058e+02;
constexpr double d714 = 0.96324553959188282948394950600e+02;
constexpr double d715 = -0.39177261675615439165231486172e+02;
constexpr double d716 = -0.14972683625798562581422125276e+03;

// Step-size controller constants (Hairer's defaults for DOP853).
constexpr double kSafety = 0.9;
constexpr double kFacMin = 0.333;  // h_new / h >= kFacMin
constexpr double kFacMax = 6.0;    // h_new / h <= kFacMax
constexpr double kExponent = 1.0 / 8.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

// Smallest admissible |h| at time t [TU].
double MinStep(double t) { return 16.0 * kEps * std::max(1.0, std::abs(t)); }

// Hairer's initial step estimate (HINIT in dop853.f), order 8.
double InitialStep(const Rhs& f, double t0, const Eigen::VectorXd& y0, const Eigen::VectorXd& f0,
                   double direction, double hmax, const PropagatorOptions& o, int* nfev) {
  const Eigen::VectorXd sk = (o.atol + o.rtol * y0.array().abs()).matrix();
  const double dnf = (f0.array() / sk.array()).square().sum();
  const double dny = (y0.array() / sk.array()).square().sum();
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min(h, hmax);
  const Eigen::VectorXd y1 = y0 + direction * h * f0;
  Eigen::VectorXd f1(y0.size());
  f(t0 + direction * h, y1, &f1);
  ++*nfev;
  double der2 = ((f1 - f0).array() / sk.array()).square().sum();
  if (!std::isfinite(der2)) return direction * std::min(h * 1e-3, hmax);
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(std::abs(der2), std::sqrt(dnf));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 1.0 / 8.0);
  h = std::min({100.0 * h, h1, hmax});
  return direction * h;
}

// Brent's method for g(t) = 0 on [a, b] with g(a) g(b) <= 0; returns t with the bracket
// narrowed to tol.
template <typename G>
double BrentRoot(const G& g, double a, double b, double fa, double fb, double tol) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * kEps * std::abs(b) + 0.5 * tol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol1 || fb == 0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      // Inverse quadratic interpolation (or secant when only two points differ).
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0)
        q = -q;
      else
        p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : (m > 0 ? tol1 : -tol1);
    fb = g(b);
  }
  return b;
}

}  // namespace

std::string PropagatorOptions::Validate() const {
  std::ostringstream os;
  if (!(rtol > 0) || !std::isfinite(rtol))
    os << "rtol must be finite and > 0, got " << rtol;
  else if (!(atol > 0) || !std::isfinite(atol))
    os << "atol must be finite and > 0, got " << atol;
  else if (!(initial_step >= 0) || !std::isfinite(initial_step))
    os << "initial_step must be finite and >= 0, got " << initial_step;
  else if (!(max_step > 0))
    os << "max_step must be > 0, got " << max_step;
  else if (max_steps <= 0)
    os << "max_steps must be > 0, got " << max_steps;
  else if (!(event_tolerance > 0) || !std::isfinite(event_tolerance))
    os << "event_tolerance must be finite and > 0, got " << event_tolerance;
  return os.str();
}

std::string ToString(PropagationStatus s) {
  switch (s) {
    case PropagationStatus::kReachedFinalTime:
      return "reached-final-time";
    case PropagationStatus::kEvent:
      return "event";
    case PropagationStatus::kMaxSteps:
      return "max-steps";
    case PropagationStatus::kStepTooSmall:
      return "step-too-small";
    case PropagationStatus::kNonFinite:
      return "non-finite";
  }
  return "unknown";
}

Eigen::VectorXd DenseStep::Evaluate(double t) const {
  const double step = h != 0 ? h : t_end - t_begin;
  const double s = step != 0 ? (t - t_begin) / step : 0.0;
  const double s1 = 1.0 - s;
  const auto& r = coefficients;
  const Eigen::VectorXd conpar = r.col(4) + s * (r.col(5) + s1 * (r.col(6) + s * r.col(7)));
  return r.col(0) + s * (r.col(1) + s1 * (r.col(2) + s * (r.col(3) + s1 * conpar)));
}

namespace {

// The stage derivatives k1..k16 of one step, the step's end state y1 and a trial state yt.
struct Dop853Stages {
  explicit Dop853Stages(int n)
      : k1(n),
        k2(n),
        k3(n),
        k4(n),
        k5(n),
        k6(n),
        k7(n),
        k8(n),
        k9(n),
        k10(n),
        k11(n),
        k12(n),
        k13(n),
        k14(n),
        k15(n),
        k16(n),
        y1(n),
        yt(n) {}
  Eigen::VectorXd k1, k2, k3, k4, k5, k6, k7, k8, k9, k10, k11, k12, k13, k14, k15, k16, y1, yt;
};

void ThrowIfInvalid(const PropagatorOptions& options, double t0, double tf) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument("PropagatorOptions: " + invalid);
  if (!std::isfinite(t0) || !std::isfinite(tf)) {
    std::ostringstream os;
    os << "IntegrateDop853: t0 = " << t0 << " and tf = " << tf << " must be finite";
    throw std::invalid_argument(os.str());
  }
}

// Stages 2-12 of the step of size h from (t, y), k1 given; returns the 8th-order increment
// (y1 = y + h * increment).
Eigen::VectorXd Dop853Step(const Rhs& f, double t, double h, const Eigen::VectorXd& y,
                           Dop853Stages* s) {
  const Eigen::VectorXd &k1 = s->k1, &k2 = s->k2, &k3 = s->k3, &k4 = s->k4, &k5 = s->k5;
  const Eigen::VectorXd &k6 = s->k6, &k7 = s->k7, &k8 = s->k8, &k9 = s->k9, &k10 = s->k10;
  const Eigen::VectorXd &k11 = s->k11, &k12 = s->k12;
  Eigen::VectorXd& yt = s->yt;
  yt = y + h * a21 * k1;
  f(t + c2 * h, yt, &s->k2);
  yt = y + h * (a31 * k1 + a32 * k2);
  f(t + c3 * h, yt, &s->k3);
  yt = y + h * (a41 * k1 + a43 * k3);
  f(t + c4 * h, yt, &s->k4);
  yt = y + h * (a51 * k1 + a53 * k3 + a54 * k4);
  f(t + c5 * h, yt, &s->k5);
  yt = y + h * (a61 * k1 + a64 * k4 + a65 * k5);
  f(t + c6 * h, yt, &s->k6);
  yt = y + h * (a71 * k1 + a74 * k4 + a75 * k5 + a76 * k6);
  f(t + c7 * h, yt, &s->k7);
  yt = y + h * (a81 * k1 + a84 * k4 + a85 * k5 + a86 * k6 + a87 * k7);
  f(t + c8 * h, yt, &s->k8);
  yt = y + h * (a91 * k1 + a94 * k4 + a95 * k5 + a96 * k6 + a97 * k7 + a98 * k8);
  f(t + c9 * h, yt, &s->k9);
  yt = y + h * (a101 * k1 + a104 * k4 + a105 * k5 + a106 * k6 + a107 * k7 + a108 * k8 + a109 * k9);
  f(t + c10 * h, yt, &s->k10);
  yt = y + h * (a111 * k1 + a114 * k4 + a115 * k5 + a116 * k6 + a117 * k7 + a118 * k8 + a119 * k9 +
                a1110 * k10);
  f(t + c11 * h, yt, &s->k11);
  yt = y + h * (a121 * k1 + a124 * k4 + a125 * k5 + a126 * k6 + a127 * k7 + a128 * k8 + a129 * k9 +
                a1210 * k10 + a1211 * k11);
  f(t + h, yt, &s->k12);
  return b1 * k1 + b6 * k6 + b7 * k7 + b8 * k8 + b9 * k9 + b10 * k10 + b11 * k11 + b12 * k12;
}

// Scaled error norm of the step from y to s.y1: the 5th-order estimator stretched by the
// 3rd-order one (Hairer); <= 1 accepts the step.
double ErrorNorm(const Dop853Stages& s, const Eigen::VectorXd& incr, const Eigen::VectorXd& y,
                 double h, const PropagatorOptions& options) {
  const int n = static_cast<int>(y.size());
  double err = 0, err2 = 0;
  for (int i = 0; i < n; ++i) {
    const double sk = options.atol + options.rtol * std::max(std::abs(y(i)), std::abs(s.y1(i)));
    const double e3 = incr(i) - bhh1 * s.k1(i) - bhh2 * s.k9(i) - bhh3 * s.k12(i);
    const double e5 = er1 * s.k1(i) + er6 * s.k6(i) + er7 * s.k7(i) + er8 * s.k8(i) +
                      er9 * s.k9(i) + er10 * s.k10(i) + er11 * s.k11(i) + er12 * s.k12(i);
    err2 += (e3 / sk) * (e3 / sk);
    err += (e5 / sk) * (e5 / sk);
  }
  double deno = err + 0.01 * err2;
  if (deno <= 0.0) deno = 1.0;
  return std::abs(h) * err * std::sqrt(1.0 / (n * deno));
}

// The step the controller proposes after a trial step of size h with error norm err: the
// retry of a rejected step (err > 1) or the next step after an accepted one.
double ProposedStep(double h, double err) {
  const double fac11 = std::pow(err, kExponent);
  if (err > 1.0) return h / std::min(1.0 / kFacMin, fac11 / kSafety);
  return h / std::clamp(fac11 / kSafety, 1.0 / kFacMax, 1.0 / kFacMin);
}

// The proposed step limited to hmax, and after a rejection to no more than the step just taken.
double LimitedStep(double hnew, double h, double hmax, double dir, bool after_reject) {
  if (std::abs(hnew) > hmax) hnew = dir * hmax;
  if (after_reject) hnew = dir * std::min(std::abs(hnew), std::abs(h));
  return hnew;
}

// The 7th-order continuous extension of the accepted step [t, t_new] of size h from y (k13 =
// f(t_new, y1) given): three more stages, counted in *nfev.
DenseStep DenseOutput(const Rhs& f, double t, double t_new, double h, const Eigen::VectorXd& y,
                      Dop853Stages* s, int* nfev) {
  const Eigen::VectorXd &k1 = s->k1, &k6 = s->k6, &k7 = s->k7, &k8 = s->k8, &k9 = s->k9;
  const Eigen::VectorXd &k10 = s->k10, &k11 = s->k11, &k12 = s->k12, &k13 = s->k13;
  const Eigen::VectorXd &k14 = s->k14, &k15 = s->k15, &k16 = s->k16;
  Eigen::VectorXd& yt = s->yt;
  DenseStep dense;
  Eigen::MatrixXd& r = dense.coefficients;
  r.resize(y.size(), 8);
  const Eigen::VectorXd ydiff = s->y1 - y;
  const Eigen::VectorXd bspl = h * k1 - ydiff;
  r.col(0) = y;
  r.col(1) = ydiff;
  r.col(2) = bspl;
  r.col(3) = ydiff - h * k13 - bspl;
  r.col(4) =
      d41 * k1 + d46 * k6 + d47 * k7 + d48 * k8 + d49 * k9 + d410 * k10 + d411 * k11 + d412 * k12;
  r.col(5) =
      d51 * k1 + d56 * k6 + d57 * k7 + d58 * k8 + d59 * k9 + d510 * k10 + d511 * k11 + d512 * k12;
  r.col(6) =
      d61 * k1 + d66 * k6 + d67 * k7 + d68 * k8 + d69 * k9 + d610 * k10 + d611 * k11 + d612 * k12;
  r.col(7) =
      d71 * k1 + d76 * k6 + d77 * k7 + d78 * k8 + d79 * k9 + d710 * k10 + d711 * k11 + d712 * k12;
  // The three extra stages of the continuous extension.
  yt = y + h * (a141 * k1 + a147 * k7 + a148 * k8 + a149 * k9 + a1410 * k10 + a1411 * k11 +
                a1412 * k12 + a1413 * k13);
  f(t + c14 * h, yt, &s->k14);
  yt = y + h * (a151 * k1 + a156 * k6 + a157 * k7 + a158 * k8 + a1511 * k11 + a1512 * k12 +
                a1513 * k13 + a1514 * k14);
  f(t + c15 * h, yt, &s->k15);
  yt = y + h * (a161 * k1 + a166 * k6 + a167 * k7 + a168 * k8 + a169 * k9 + a1613 * k13 +
                a1614 * k14 + a1615 * k15);
  f(t + c16 * h, yt, &s->k16);
  *nfev += 3;
  r.col(4) = h * (r.col(4) + d413 * k13 + d414 * k14 + d415 * k15 + d416 * k16);
  r.col(5) = h * (r.col(5) + d513 * k13 + d514 * k14 + d515 * k15 + d516 * k16);
  r.col(6) = h * (r.col(6) + d613 * k13 + d614 * k14 + d615 * k15 + d616 * k16);
  r.col(7) = h * (r.col(7) + d713 * k13 + d714 * k14 + d715 * k15 + d716 * k16);
  dense.t_begin = t;
  dense.t_end = t_new;
  dense.h = h;
  return dense;
}

// The earliest sign change of the events within the step [t, t_new] (g_prev at t, the values
// at (t_new, y1) into *g_new), located on the dense output; returns its index (-1 for none)
// and its time in *t_event.
int EarliestEvent(const std::vector<EventFunction>& events, const std::vector<double>& g_prev,
                  const DenseStep& dense, double t, double t_new, const Eigen::VectorXd& y1,
                  double dir, double tolerance, std::vector<double>* g_new, double* t_event) {
  int fired = -1;
  *t_event = 0;
  g_new->assign(events.size(), 0.0);
  for (size_t e = 0; e < events.size(); ++e) {
    (*g_new)[e] = events[e].g(t_new, y1);
    const double ga = g_prev[e], gb = (*g_new)[e];
    const bool change = ga != 0 && (gb == 0 || (ga > 0) != (gb > 0));
    if (!change) continue;
    auto g_of = [&](double s) { return events[e].g(s, dense.Evaluate(s)); };
    const double te = BrentRoot(g_of, t, t_new, ga, gb, tolerance);
    if (fired < 0 || (te - *t_event) * dir < 0) {
      fired = static_cast<int>(e);
      *t_event = te;
    }
  }
  return fired;
}

// Ends the integration at the event `fired` at t_event within the step `dense` ending at
// (t_new, y1).
void StopAtEvent(int fired, double t_event, double t_new, const Eigen::VectorXd& y1,
                 DenseStep dense, bool record_steps, GenericResult* res) {
  const Eigen::VectorXd x_event = t_event == t_new ? y1 : dense.Evaluate(t_event);
  dense.t_end = t_event;
  res->t.push_back(t_event);
  res->x.push_back(x_event);
  if (record_steps) res->dense.push_back(std::move(dense));
  res->t_final = t_event;
  res->x_final = x_event;
  res->status = PropagationStatus::kEvent;
  res->event_index = fired;
}

// The state of one integration: the current point and step, the stage vectors, the event
// values at the current point and the result being built.
class Dop853Integrator {
 public:
  Dop853Integrator(const Rhs& f, double t0, const Eigen::VectorXd& x0, double tf,
                   const std::vector<EventFunction>& events, const PropagatorOptions& options)
      : f_(f),
        events_(events),
        o_(options),
        tf_(tf),
        dir_(tf > t0 ? 1.0 : -1.0),
        hmax_(std::min(options.max_step, std::abs(tf - t0))),
        want_dense_(options.record_steps || !events.empty()),
        k_(static_cast<int>(x0.size())),
        t_(t0),
        y_(x0) {
    res_.t.push_back(t0);
    res_.x.push_back(x0);
    res_.t_final = t0;
    res_.x_final = x0;
  }

  GenericResult Run() {
    if (Start()) Steps();
    return std::move(res_);
  }

 private:
  enum class Outcome { kRejected, kAccepted, kEvent };

  // k1, the initial step and the event values at t0; false when there is no step to take.
  bool Start() {
    if (!AllFinite(y_)) {
      res_.status = PropagationStatus::kNonFinite;
      return false;
    }
    if (tf_ == t_) {
      res_.status = PropagationStatus::kReachedFinalTime;
      return false;
    }
    f_(t_, y_, &k_.k1);
    res_.rhs_evaluations = 1;
    if (!AllFinite(k_.k1)) {
      res_.status = PropagationStatus::kNonFinite;
      return false;
    }
    h_ = o_.initial_step > 0
             ? dir_ * std::min(o_.initial_step, hmax_)
             : InitialStep(f_, t_, y_, k_.k1, dir_, hmax_, o_, &res_.rhs_evaluations);
    g_prev_.resize(events_.size());
    for (size_t e = 0; e < events_.size(); ++e) g_prev_[e] = events_[e].g(t_, y_);
    return true;
  }

  // Steps until tf, an event or a failure.
  void Steps() {
    int nsteps = 0;
    while (true) {
      if (nsteps >= o_.max_steps) {
        res_.status = PropagationStatus::kMaxSteps;
        break;
      }
      if (std::abs(h_) < MinStep(t_)) {
        res_.status =
            last_nonfinite_ ? PropagationStatus::kNonFinite : PropagationStatus::kStepTooSmall;
        break;
      }
      bool last = false;
      if ((t_ + 1.01 * h_ - tf_) * dir_ > 0.0) {
        h_ = tf_ - t_;
        last = true;
      }
      ++nsteps;
      double hnew = 0;
      const Outcome outcome = Attempt(last ? tf_ : t_ + h_, &hnew);
      if (outcome == Outcome::kEvent) return;
      if (outcome == Outcome::kRejected) continue;
      if (last) {
        res_.status = PropagationStatus::kReachedFinalTime;
        break;
      }
      h_ = LimitedStep(hnew, h_, hmax_, dir_, reject_);
      reject_ = false;
    }
    res_.t_final = t_;
    res_.x_final = y_;
    if (!o_.record_steps && res_.t.back() != t_) {
      res_.t.push_back(t_);
      res_.x.push_back(y_);
    }
  }

  // One attempt at the step h_ from (t_, y_) to t_new: rejected (h_ set for the retry),
  // accepted (the point advanced to t_new, *hnew the step proposed next) or ended at an event.
  Outcome Attempt(double t_new, double* hnew) {
    const Eigen::VectorXd incr = Dop853Step(f_, t_, h_, y_, &k_);
    res_.rhs_evaluations += 11;
    k_.y1 = y_ + h_ * incr;
    const double err = ErrorNorm(k_, incr, y_, h_, o_);
    if (!std::isfinite(err) || !AllFinite(k_.y1)) return RejectNonFinite();
    *hnew = ProposedStep(h_, err);
    if (err > 1.0) {
      reject_ = true;
      ++res_.rejected_steps;
      last_nonfinite_ = false;
      h_ = *hnew;
      return Outcome::kRejected;
    }
    f_(t_new, k_.y1, &k_.k13);
    ++res_.rhs_evaluations;
    if (!AllFinite(k_.k13)) return RejectNonFinite();
    last_nonfinite_ = false;
    ++res_.accepted_steps;

    DenseStep dense;
    if (want_dense_) dense = DenseOutput(f_, t_, t_new, h_, y_, &k_, &res_.rhs_evaluations);
    double t_event = 0;
    const int fired = EarliestEvent(events_, g_prev_, dense, t_, t_new, k_.y1, dir_,
                                    o_.event_tolerance, &g_new_, &t_event);
    if (fired >= 0) {
      StopAtEvent(fired, t_event, t_new, k_.y1, std::move(dense), o_.record_steps, &res_);
      return Outcome::kEvent;
    }
    std::swap(g_prev_, g_new_);
    t_ = t_new;
    y_ = k_.y1;
    k_.k1 = k_.k13;
    if (o_.record_steps) {
      res_.t.push_back(t_);
      res_.x.push_back(y_);
      res_.dense.push_back(std::move(dense));
    }
    return Outcome::kAccepted;
  }

  // A trial step that overflowed or hit a singularity: shrink hard and retry.
  Outcome RejectNonFinite() {
    last_nonfinite_ = true;
    ++res_.rejected_steps;
    h_ *= 0.1;
    reject_ = true;
    return Outcome::kRejected;
  }

  const Rhs& f_;
  const std::vector<EventFunction>& events_;
  const PropagatorOptions& o_;
  const double tf_, dir_, hmax_;
  const bool want_dense_;
  Dop853Stages k_;
  double t_, h_ = 0;
  Eigen::VectorXd y_;
  std::vector<double> g_prev_, g_new_;
  bool reject_ = false, last_nonfinite_ = false;
  GenericResult res_;
};

}  // namespace

GenericResult IntegrateDop853(const Rhs& f, double t0, const Eigen::VectorXd& x0, double tf,
                              const std::vector<EventFunction>& events,
                              const PropagatorOptions& options) {
  ThrowIfInvalid(options, t0, tf);
  return Dop853Integrator(f, t0, x0, tf, events, options).Run();
}

}  // namespace sailtraj
