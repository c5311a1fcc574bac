// The paper's C++ listings (Fridenfalk 2014, Figs. 7-11), transcribed for the
// Section III timing and as a cross-check of pchip.paper (tests/test_timing.py).
// Gaps filled exactly as in pchip.paper: b1 from Eq. (22); CX_Inv, CX_Mult,
// CX_Add, CX_Mk by their textbook formulas.  InvPCHIP (Newton, Eqs. 10-11) is
// not listed in the paper; it is written here as pchip.paper.inv_pchip_newton.
//
// Usage:  paper_listing time CALLS < params     (1000 lines "x0 x1 x2 x3 y")
//             prints "newton_ns analytic_ns checksum"
//         paper_listing eval < params           prints "t_newton t_analytic" per line
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

struct CMPLX {double x; double y;};

static CMPLX CX_Mk(double x, double y){ CMPLX r; r.x = x; r.y = y; return r; }
static CMPLX CX_Add(CMPLX u, CMPLX v, CMPLX w){ return CX_Mk(u.x + v.x + w.x, u.y + v.y + w.y); }
static CMPLX CX_Inv(CMPLX z){ double d = z.x * z.x + z.y * z.y; return CX_Mk(z.x / d, -z.y / d); }
static CMPLX CX_Mult(CMPLX u, CMPLX v){ return CX_Mk(u.x * v.x - u.y * v.y, u.x * v.y + u.y * v.x); }

static CMPLX CX_Power(CMPLX b, double e){                       // Fig. 7
    double L1 = sqrt(b.x * b.x + b.y * b.y), L2 = pow(L1,e);
    double A1 = atan2(b.y,b.x), A2 = e * A1;
    CMPLX ret; ret.x = L2 * cos(A2); ret.y = L2 * sin(A2);
    return ret;
}

static double Poly1(double C, double D){                        // Fig. 8
    if (fabs(C) < 1e-20) return .5;
    double t = -D/C;
    return t >= 0. && t <= 1. ? t : -1.;
}

static double Poly2(double B, double C, double D){              // Fig. 9
    if (fabs(B) < 1e-20){return Poly1(C,D);}
    double c1 = 1./(2.*B);
    double c2 = C*C - 4*B*D;
    if (c2 < 0.) return -1.;
    if (fabs(c2) < 1e-20){
        double x = - C * c1;
        if (x >= 0. && x <= 1.) return x;
        return -1.;
    }
    double c3 = sqrt(c2);
    double t1 = - c1 * (C - c3);
    if (t1 >= 0. && t1 <= 1.) return t1;
    double t2 = - c1 * (C + c3);
    return t2 >= 0. && t2 <= 1. ? t2 : -1;
}

static double Poly3(double A, double B, double C, double D){    // Fig. 10
    if (fabs(A) < 1e-20){return Poly2(B,C,D);}
    double a0, a1, a2, a3, b0, e0 = 1e-7, e1 = 1.+e0, u0, u1, u2;
    CMPLX b1, c1, c2, t1, t2, t3, u3, u3_inv, u4, v1, v2, w1, w2;
    a0 = 9.*A*B*C - 27.*A*A*D - 2.*B*B*B;
    a1 = 3.*A*C - B*B; a2 = pow(2.,1./3.); a3 = sqrt(3.);
    b0 = a0*a0 + 4.*a1*a1*a1;
    u0 = 1./(6.*a2*A);
    u1 = 2.*u0*a1/a2;
    u2 = - a1*a2/(3.*A);
    // b1 is not computed in the published listing; restored from Eq. (22).
    if (b0 >= 0.) b1 = CX_Mk(a0 + sqrt(b0), 0.); else b1 = CX_Mk(a0, sqrt(-b0));
    u3 = CX_Power(b1,1./3.);
    u3_inv = CX_Inv(u3);
    u4 = CX_Mk(-B/(3.*A),0.);
    v1 = CX_Mk(-u0*u3.x,-u0*u3.y);
    v2 = CX_Mk(u1*u3_inv.x,u1*u3_inv.y);
    w1 = CX_Mk(1.,a3); w2 = CX_Mk(1.,-a3);
    c1 = CX_Mult(v1,w1); c2 = CX_Mult(v2,w2);
    t2 = CX_Add(c1,c2,u4);
    if (fabs(t2.y) < e0 && t2.x >= -e0 && t2.x <= e1) return t2.x;
    c1 = CX_Mk(2.*u0*u3.x,2.*u0*u3.y);
    c2 = CX_Mk(u2*u3_inv.x,u2*u3_inv.y);
    t1 = CX_Add(c1,c2,u4);
    if (fabs(t1.y) < e0 && t1.x >= -e0 && t1.x <= e1) return t1.x;
    c1 = CX_Mult(v1,w2); c2 = CX_Mult(v2,w1);
    t3 = CX_Add(c1,c2,u4);
    return fabs(t3.y) < e0 && t3.x >= -e0 && t3.x <= e1 ? t3.x : -1.;
}

static void Tangents(double x0, double x1, double x2, double x3, double &m1, double &m2){
    double a0, a1, d0, d1, d2, den, eps = 1e-20;                 // Fig. 11
    d0 = x1 - x0; d1 = x2 - x1; d2 = x3 - x2;
    a0 = d0 * d1 < 0.; a1 = d1 * d2 < 0.;
    bool b = fabs(d1) < eps;
    if (a0 || fabs(d0) < eps || b ||
        fabs(den = 1./d0 + 1./d1) < eps) m1 = 0.;
    else m1 = 2./den;
    if (a1 || b || fabs(d2) < eps ||
        fabs(den = 1./d1 + 1./d2) < eps) m2 = 0.;
    else m2 = 2./den;
}

static double InvPCHIP_Poly3(double x0, double x1, double x2, double x3, double y){
    double A, B, C, D, m1, m2;                                   // Fig. 11
    Tangents(x0, x1, x2, x3, m1, m2);
    A = 2.*x1 - 2.*x2 + m1 + m2;
    B = -3.*x1 + 3.*x2 - 2.*m1 - m2;
    C = m1;
    D = x1 - y;
    double t = Poly3(A,B,C,D);
    return t < 0. ? 0. : t > 1. ? 1. : t;
}

static double InvPCHIP(double x0, double x1, double x2, double x3, double y,
                       double delta = 1e-9){                     // Eqs. (10)-(11)
    double m1, m2, t = .5;
    Tangents(x0, x1, x2, x3, m1, m2);
    for (int n = 0; n < 100; n++){
        double t2 = t*t, t3 = t2*t;
        double f = (2.*t3 - 3.*t2 + 1.)*x1 + (-2.*t3 + 3.*t2)*x2
                 + (t3 - 2.*t2 + t)*m1 + (t3 - t2)*m2 - y;
        double fp = (6.*t2 - 6.*t)*x1 + (-6.*t2 + 6.*t)*x2
                  + (3.*t2 - 4.*t + 1.)*m1 + (3.*t2 - 2.*t)*m2;
        if (fp == 0.) break;
        double t_new = t - f/fp;
        double step = fabs(t_new - t);
        t = t_new;
        if (step < delta || std::isnan(t_new)) break;
    }
    return t < 0. ? 0. : t > 1. ? 1. : t;
}

int main(int argc, char **argv){
    if (argc < 2) { std::fprintf(stderr, "usage: paper_listing time CALLS | eval\n"); return 2; }
    std::vector<double> p;
    double v;
    while (std::scanf("%lf", &v) == 1) p.push_back(v);
    size_t n = p.size() / 5;
    if (n == 0) { std::fprintf(stderr, "no parameters on stdin\n"); return 2; }
    if (std::strcmp(argv[1], "eval") == 0){
        for (size_t i = 0; i < n; i++){
            const double *q = &p[5*i];
            std::printf("%.17g %.17g\n", InvPCHIP(q[0],q[1],q[2],q[3],q[4]),
                        InvPCHIP_Poly3(q[0],q[1],q[2],q[3],q[4]));
        }
        return 0;
    }
    long long calls = argc > 2 ? std::atoll(argv[2]) : 1000000;
    volatile double sink = 0.;
    double acc = 0.;
    auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < calls; i++){ const double *q = &p[5*(i % n)]; acc += InvPCHIP(q[0],q[1],q[2],q[3],q[4]); }
    auto t1 = std::chrono::steady_clock::now();
    sink = acc; acc = 0.;
    for (long long i = 0; i < calls; i++){ const double *q = &p[5*(i % n)]; acc += InvPCHIP_Poly3(q[0],q[1],q[2],q[3],q[4]); }
    auto t2 = std::chrono::steady_clock::now();
    sink = sink + acc;
    double ns1 = std::chrono::duration<double, std::nano>(t1 - t0).count() / calls;
    double ns2 = std::chrono::duration<double, std::nano>(t2 - t1).count() / calls;
    std::printf("%.6f %.6f %.17g\n", ns1, ns2, (double)sink);
    return 0;
}
