"""Shared derivations for the "Saturn V class (AS-506 based)" data set.

Everything here is computed from the copies in ../sources/ and from constants quoted with their
grade and source (shared/reference/saturn-v-as506-data.md, "the sheet", section numbers given).
x is metres forward of the F-1 gimbal plane (STA 100): x = (STA - 100) * 0.0254.
"""
import csv
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCES = os.path.join(HERE, "..", "sources")

IN = 0.0254
G0 = 9.80665


def sta(s_in):
    """Saturn V station (in) -> x above the gimbal plane (m); sheet section 2.1 [P]."""
    return (s_in - 100.0) * IN


def read_csv(name):
    """Rows (dicts of strings) of a source CSV: '#' comment lines, one header line."""
    with open(os.path.join(SOURCES, name), newline="") as f:
        lines = [ln for ln in f if not ln.startswith("#") and ln.strip()]
    return list(csv.DictReader(lines))


# ---------------------------------------------------------------- US Standard Atmosphere 1976
R_GAS = 8314.32 / 28.9644   # J/(kg K), sheet section 8
GAMMA = 1.4
R0_GEOPOT = 6356766.0
_LAYERS = [  # H_b (m'), L_b (K/m'), T_b (K), P_b (Pa): sheet section 8 (COESA 1976)
    (0.0, -6.5e-3, 288.15, 101325.0),
    (11000.0, 0.0, 216.65, 22632.06),
    (20000.0, 1.0e-3, 216.65, 5474.889),
    (32000.0, 2.8e-3, 228.65, 868.0187),
    (47000.0, 0.0, 270.65, 110.9063),
    (51000.0, -2.8e-3, 270.65, 66.93887),
    (71000.0, -2.0e-3, 214.65, 3.956420),
]


def us76(z):
    """US-1976 atmosphere at geometric altitude z (m), 0 <= z <= 86 km: (T K, p Pa, rho, a m/s)."""
    if not -1000.0 <= z <= 86000.0:
        raise ValueError(f"us76: altitude {z} m outside -1..86 km")
    h = R0_GEOPOT * z / (R0_GEOPOT + z)
    hb, lb, tb, pb = [ly for ly in _LAYERS if ly[0] <= max(h, 0.0)][-1]
    t = tb + lb * (h - hb)
    if lb != 0.0:
        p = pb * (tb / t) ** (G0 / (R_GAS * lb))
    else:
        p = pb * math.exp(-G0 * (h - hb) / (R_GAS * tb))
    return t, p, p / (R_GAS * t), math.sqrt(GAMMA * R_GAS * t)


# ---------------------------------------------------------------- PFT Table B-II -> Earth-relative
OMEGA_E = 7.292115e-5           # rad/s, PFT header
LAT_PAD = math.radians(28.6084)  # geodetic, PFT header
AZ = math.radians(72.058)       # flight azimuth, PFT header
FISCHER_A, FISCHER_F = 6378166.0, 1.0 / 298.3   # Fischer 1960 ellipsoid [R] (PFT frame is tied to it)
# Earth's spin axis in PACSS 13 (X up, Y = Z x X, Z downrange; axes fixed in space):
SPIN = np.array([math.sin(LAT_PAD), -math.cos(LAT_PAD) * math.sin(AZ), math.cos(LAT_PAD) * math.cos(AZ)])


def geodetic_height(r):
    """Height above the Fischer-1960 ellipsoid of a point r (m) in PACSS 13 (Bowring iteration)."""
    z = float(r @ SPIN)
    rho = float(np.linalg.norm(r - z * SPIN))
    e2 = FISCHER_F * (2 - FISCHER_F)
    lat = math.atan2(z, rho * (1 - e2))
    for _ in range(8):
        n = FISCHER_A / math.sqrt(1 - e2 * math.sin(lat) ** 2)
        h = rho / math.cos(lat) - n
        lat = math.atan2(z, rho * (1 - e2 * n / (n + h)))
    return h


def pft_rows():
    """PFT rows to OECO, sorted: t, r (m), v (m/s), a (m/s^2) in PACSS 13."""
    rows = [r for r in read_csv("as506_pft_table_b2_ascent.csv") if float(r["time"]) <= 161.631]
    t = np.array([float(r["time"]) for r in rows])
    pos = np.array([[float(r[k]) * 1e3 for k in ("xs_km", "ys_km", "zs_km")] for r in rows])
    vel = np.array([[float(r[k]) for k in ("dxs", "dys", "dzs")] for r in rows])
    acc = np.array([[float(r[k]) for k in ("ddxs", "ddys", "ddzs")] for r in rows])
    order = np.argsort(t)
    return t[order], pos[order], vel[order], acc[order]


def _hermite(t, ts, y, dy):
    """Cubic Hermite interpolation of y (with derivative dy) at times t."""
    i = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 2)
    h = ts[i + 1] - ts[i]
    s = ((t - ts[i]) / h)[:, None]
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    hh = h[:, None]
    return h00 * y[i] + h10 * hh * dy[i] + h01 * y[i + 1] + h11 * hh * dy[i + 1]


def trajectory(t):
    """Altitude above the pad's ellipsoid height (m) and Earth-relative speed (m/s) at times t.

    Positions are Hermite-interpolated with the tabulated velocities, velocities with the
    tabulated (total inertial) accelerations, so both are C1 and consistent with B-II."""
    ts, pos, vel, acc = pft_rows()
    r = _hermite(t, ts, pos, vel)
    v = _hermite(t, ts, vel, acc)
    v_rel = v - np.cross(OMEGA_E * SPIN, r)
    h_pad = geodetic_height(pos[0])
    alt = np.array([geodetic_height(ri) for ri in r]) - h_pad
    return alt, np.linalg.norm(v_rel, axis=1)


# ---------------------------------------------------------------- launch-day air (effective factors)
# Effective density factor k_rho(z) = q_published / q_US76 on the PFT trajectory, at the FER Fig. 4-4
# points [P-fig] and FER Table 4-1 max q (35.2 kPa at 83.0 s) [P]; surface 0.946 [P] (FER App. A via
# S1); 47.7 km: 1.10 [E] (sheet section 1.2: "launch day about +10 %" at 140 s); held above.
# It absorbs the launch-day density (FER App. A: 1.151 at 13.6 km) and the along-track wind
# (q uses the Earth-relative V, so a tail wind shows up as a lower factor).
Q_PUBLISHED = [(40.0, 8.71e3), (60.0, 22.9e3), (80.0, 34.3e3), (83.0, 35.2e3), (90.0, 32.4e3),
               (100.0, 23.6e3), (120.0, 8.7e3)]
K_RHO_SURFACE = 0.946
K_RHO_HIGH = (47710.0, 1.10)
# Effective sound-speed factor k_a(z): sqrt(1/0.946) at the surface (the measured surface density
# deficit taken as a warm surface at standard pressure) [D]; at the 66.3-s altitude chosen so that
# Mach = 1.000 at 66.3 s (FER Table 4-1, PFT event row) [D]; 1 (US-76) from 13.5 km up [E].
T_MACH1 = 66.3
Z_KA_TOP = 13500.0


def density_knots():
    """(z, k_rho) knots of the effective launch-day density factor."""
    t = np.array([p[0] for p in Q_PUBLISHED])
    alt, v = trajectory(t)
    q76 = np.array([0.5 * us76(z)[2] * vi * vi for z, vi in zip(alt, v)])
    z = np.concatenate([[0.0], alt, [K_RHO_HIGH[0]]])
    k = np.concatenate([[K_RHO_SURFACE], np.array([p[1] for p in Q_PUBLISHED]) / q76, [K_RHO_HIGH[1]]])
    return z, k


def sound_speed_knots():
    """(z, k_a) knots of the effective launch-day sound-speed factor."""
    alt, v = trajectory(np.array([T_MACH1]))
    return (np.array([0.0, alt[0], Z_KA_TOP]),
            np.array([math.sqrt(1.0 / K_RHO_SURFACE), v[0] / us76(alt[0])[3], 1.0]))


def launch_day_air(alt):
    """rho (kg/m^3), a (m/s), p (Pa) of the effective launch-day air at altitudes alt (m)."""
    zr, kr = density_knots()
    za, ka = sound_speed_knots()
    std = np.array([us76(z) for z in alt])
    return std[:, 2] * np.interp(alt, zr, kr), std[:, 3] * np.interp(alt, za, ka), std[:, 1]


# ---------------------------------------------------------------- thrust, drag, aerodynamics
S_A = 79.46          # m^2, reference area pi D^2/4, D = 10.058 m [P] TM X-53770, REF504
D_REF = 10.058       # m, reference length (caliber) [P]
# Forebody axial-force coefficient C_Af(M), D5-15796-1 Fig. 2-8 (AS-502/503) [P-fig] via S1.
C_AF = ([0.0, 0.4, 0.6, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0],
        [0.141, 0.141, 0.153, 0.203, 0.285, 0.397, 0.477, 0.562, 0.505, 0.430, 0.388, 0.361,
         0.302, 0.229, 0.189, 0.147])
# Base pressure differential P_b - P_inf (Pa) versus altitude (m), D5-15796-1 Fig. 2-7 (AS-503) [P-fig].
BASE_DP = ([0.0, 1000.0, 6000.0, 9600.0, 17000.0, 35000.0, 50000.0],
           [-260.0, -1030.0, -3600.0, 0.0, 4150.0, 730.0, 0.0])
BASE_K = 0.798       # F_Ab = -0.798 (P_b - P_inf) S, D5-15796-1 section 2.3 [P] via S1
# Full stack, S-IC flight configuration with LES: REF504 Figs 3-3, 3-4 [P-fig] via S1.
AERO_M = [0, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0, 1.1, 1.2, 1.3, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0]
AERO_CNA_DEG = [0.0773, 0.0785, 0.0818, 0.0886, 0.0934, 0.0987, 0.0998, 0.0999, 0.0981, 0.0939, 0.0894,
                0.0822, 0.0774, 0.0744, 0.0717, 0.0712, 0.0712, 0.0699, 0.0731, 0.0802]
AERO_XCP_CAL = [3.50, 3.442, 3.334, 3.140, 3.002, 2.838, 2.795, 2.842, 3.052, 3.284, 3.503, 3.88, 4.197,
                4.352, 4.432, 4.453, 4.449, 4.441, 4.673, 5.088]
T_CECO, T_OECO = 135.2, 161.63
# F_c: 4/5 of F while five engines burn; F after the centre engine's tail-off. The digitised curve
# (0.16 s/pixel) starts dropping after 134.0 s and is flat again at 136.5 s; in between the outboard
# thrust is interpolated linearly [D].
FC_BLEND = (134.0, 136.5)


def thrust(t):
    rows = read_csv("as506_fer_fig5_3_sic_thrust.csv")
    ts = np.array([float(r["time"]) for r in rows])
    f = np.array([float(r["value"]) for r in rows]) * 1e6
    return np.interp(t, ts, f)


def control_thrust(t):
    a, b = FC_BLEND
    fa, fb = 0.8 * thrust(np.array([a]))[0], thrust(np.array([b]))[0]
    blend = fa + (fb - fa) * (t - a) / (b - a)
    return np.where(t <= a, 0.8 * thrust(t), np.where(t >= b, thrust(t), blend))


def drag(mach, q, alt):
    """Axial force F_A = C_Af(M) q S + F_Ab (N), D5-15796-1 flight-evaluated model."""
    base = -BASE_K * np.interp(alt, *BASE_DP, right=0.0) * S_A
    return np.interp(mach, *C_AF) * q * S_A + base


def aero(mach):
    """C_Nalpha (1/rad) and x_cp (m above the gimbal); values beyond M 7 held."""
    cna = np.interp(mach, AERO_M, AERO_CNA_DEG) * 180.0 / math.pi
    return cna, np.interp(mach, AERO_M, AERO_XCP_CAL) * D_REF


def tilt_command(t):
    """chi_c (rad) from the AS-506 reconstruction (sources/as506_tilt_reconstruction.csv).

    chi_c = -chi_Y (positive = nose pitched downrange); 0 before the program start, held after
    arrest, command-rate limited to 1 deg/s (GE504) on the sampled grid."""
    rows = read_csv("as506_tilt_reconstruction.csv")
    segs = [(float(r["start_s"]), [float(r[k]) for k in ("c0_deg", "c1_deg_s", "c2_deg_s2", "c3_deg_s3",
                                                          "c4_deg_s4")]) for r in rows if r["segment"].isdigit()]
    scal = {r["segment"]: float(r["start_s"]) for r in rows if not r["segment"].isdigit()}
    t1 = 0.63  # range time of T1 (FER Table 2-1)
    out = np.zeros_like(t)
    for i, ti in enumerate(t):
        tr = min(ti, scal["arrest_range"])
        if ti < scal["start_range"]:
            continue
        tau = tr - t1
        c = [s[1] for s in segs if s[0] <= tau][-1]
        out[i] = -sum(cn * tau**n for n, cn in enumerate(c))
    if t[-1] >= scal["arrest_range"]:
        out[t >= scal["arrest_range"]] = -scal["hold_deg"]
    for i in range(1, len(t)):  # 1 deg/s rate limit
        step = 1.0 * (t[i] - t[i - 1])
        out[i] = min(max(out[i], out[i - 1] - step), out[i - 1] + step)
    return np.radians(out)


# ---------------------------------------------------------------- mass model
R_BODY = 5.029                    # m, S-IC/S-II radius 198 in [P]/[D] (outer; used for the columns)
R_SIVB = 3.302                    # m, S-IVB radius 130 in [P]
RHO_LOX, RHO_RP1, RHO_LH2 = 1141.0, 820.0, 70.8   # kg/m^3 [R] (sheet section 4.3 uses the first two)
M_F1 = 8391.0                     # kg per F-1, MSFC sign 18,500 lb [S]
L_E = 1.8                         # m, gimbal to F-1 CG [E] (sheet section 5.3)
I_E = 4.4e4                       # kg m^2 per F-1 about the gimbal [E]: 8391 (1.8^2 + 1.4^2)
X_NOSE = sta(-115.36) + 110.6     # m: nozzle exit + overall height 363 ft [S] = LES tip
X_BEAM0 = -L_E                    # beam starts at the engines' CG (the lumped F-1 masses)

# Dry rows of FER Table 20-10 [P]: mass (kg), CG station (in), pitch I about own CG (kg m^2),
# and the span (m) over which the beam spreads them as two uniform blocks [E].
DRY = [  # name, mass, CG STA, I_own, span, split (None = mid-span)
    ("S-IC stage dry (incl. 5 F-1)", 130422.0, 368.8, 1.6578e7, None, None),
    ("S-IC/S-II interstage", 5255.0, 1638.8, 8.0e4, (sta(1541.0), sta(1760.0)), None),
    ("S-II stage dry", 36158.0, 1892.3, 1.997e6, (sta(1564.0), sta(2519.0)), None),
    ("S-II/S-IVB interstage", 3650.0, 2595.9, 4.3e4, (sta(2519.0), sta(2746.5)), None),
    ("S-IVB stage dry", 11273.0, 2856.7, 2.96e5, (64.0, sta(3222.56)), None),
    ("IU", 1940.0, 3244.7, 1.0e4, (sta(3222.56), sta(3258.56)), None),
    ("spacecraft (CSM, LM, SLA, LES)", 48626.0, 3608.6, 1.55e6, (sta(3258.56), None), None),
]
S_IC_STRUCT_SPAN = (X_BEAM0, sta(225.0), sta(1541.0))  # thrust structure/fins block | tanks/skirts shell
# Upper-stage propellants that do not drain in S-IC flight [P] masses, centroids S1 (M/L):
UPPER_PROP = [  # name, mass, centroid STA, radius, density
    ("S-II LH2", 71720.0, 2196.0, R_BODY, RHO_LH2),
    ("S-IVB LOX", 87315.0, 2788.0, R_SIVB, RHO_LOX),
    ("S-IVB LH2", 19780.0, 3008.0, R_SIVB, RHO_LH2),
]
M_FIRST_MOTION, M_SIC_FIRST_MOTION = 2899008.0, 2239381.0   # FER Tables 20-1, 20-9 [P]
# S-IC propellant on board (tanks + lines), FER Table 5-2 [P]: (t, LOX, RP-1)
SIC_PROP = [(0.3, 1468594.0, 637830.0), (135.2, 216633.0, 99059.0), (161.63, 18041.0, 13954.0)]
M_CECO, M_OECO = 1110189.0, 827292.0                        # FER Table 20-1 [P]
SII_LOX = (371515.0, 1836.0)      # kg [P], centroid STA (S1, L)
SIC_CENTROID_STA = {"LOX": 1130.2, "RP-1": 470.6}   # at first motion, incl. lines (S1 from FER)
X_SIC_OTHER = 30.0                # m: S-IC pressurant/other, in the LOX tank (He bottles, GOX) [E]
X_UPPER_OTHER = 52.0              # m: unassigned upper-stack mass (S-II/S-IVB fluids, frost) [E]
XCG_PUBLISHED = {0.3: sta(1192.0), 161.63: sta(1828.9)}     # FER Table 20-10 [P]
I_PUBLISHED = {0.3: 9.143e8, 161.63: 4.405e8}               # FER Table 20-10 [P]


def dry_x(row):
    return sta(row[2])


def upper_total():
    return M_FIRST_MOTION - M_SIC_FIRST_MOTION


def constants():
    """Masses that do not change in S-IC flight, and the S-IC 'other' mass (pressurant etc.)."""
    sic_other = M_SIC_FIRST_MOTION - DRY[0][1] - SIC_PROP[0][1] - SIC_PROP[0][2]
    upper_named = sum(r[1] for r in DRY[1:]) + sum(p[1] for p in UPPER_PROP) + SII_LOX[0]
    return sic_other, upper_total() - upper_named


def sic_propellant(t):
    """LOX and RP-1 on board (kg), linear in time between the FER Table 5-2 points [E], and the
    GOX/pressurant gained (kg) that closes the FER Table 20-1 vehicle masses [D]."""
    ts = [p[0] for p in SIC_PROP]
    lox = np.interp(t, ts, [p[1] for p in SIC_PROP])
    rp1 = np.interp(t, ts, [p[2] for p in SIC_PROP])
    sic_other, _ = constants()
    fixed = upper_total() + DRY[0][1] + sic_other
    gain_pts = [m - fixed - p[1] - p[2] for m, p in zip((M_FIRST_MOTION, M_CECO, M_OECO), SIC_PROP)]
    return lox, rp1, np.interp(t, ts, gain_pts)


def column_area():
    return math.pi * R_BODY**2


def sic_column_bottoms():
    """Bottoms (m) of the S-IC LOX and RP-1 columns so that at first motion the columns' centroids
    are the FER overall liquid centroids (lines included) [D]."""
    a = column_area()
    h_lox = SIC_PROP[0][1] / (RHO_LOX * a)
    h_rp1 = SIC_PROP[0][2] / (RHO_RP1 * a)
    return sta(SIC_CENTROID_STA["LOX"]) - h_lox / 2, sta(SIC_CENTROID_STA["RP-1"]) - h_rp1 / 2


def sii_lox_bottom():
    h = SII_LOX[0] / (RHO_LOX * column_area())
    return sta(SII_LOX[1]) - h / 2


def solid_cylinder_own_I(m, radius, density):
    length = m / (density * math.pi * radius**2)
    return m * (radius**2 / 4 + length**2 / 12)


def tank_contents(t):
    """Liquid masses of the three [[tanks]] columns (kg): S-IC RP-1, S-IC LOX (+GOX gained), S-II LOX."""
    lox, rp1, gain = sic_propellant(t)
    return rp1, lox + gain, np.full_like(t, SII_LOX[0])


def mass_properties(t):
    """m, x_cg, I (about the CG) of the model at times t: FER dry rows with their own inertias,
    settled propellant columns as solid cylinders (S1 convention, sheet section 2.3), point masses."""
    rp1, lox, sii = tank_contents(t)
    sic_other, upper_other = constants()
    b_lox, b_rp1 = sic_column_bottoms()
    a = column_area()
    items = [(np.full_like(t, r[1]), np.full_like(t, dry_x(r)), np.full_like(t, r[3])) for r in DRY]
    for m, bot, rho in ((rp1, b_rp1, RHO_RP1), (lox, b_lox, RHO_LOX), (sii, sii_lox_bottom(), RHO_LOX)):
        h = m / (rho * a)
        items.append((m, bot + h / 2, m * (R_BODY**2 / 4 + h**2 / 12)))
    for name, m, s, rad, rho in UPPER_PROP:
        items.append((np.full_like(t, m), np.full_like(t, sta(s)), np.full_like(t, solid_cylinder_own_I(m, rad, rho))))
    for m, x in ((sic_other, X_SIC_OTHER), (upper_other, X_UPPER_OTHER)):
        items.append((np.full_like(t, m), np.full_like(t, x), np.zeros_like(t)))
    mt = sum(i[0] for i in items)
    xcg = sum(i[0] * i[1] for i in items) / mt
    inertia = sum(i[2] + i[0] * (i[1] - xcg) ** 2 for i in items)
    return mt, xcg, inertia


def corrected_mass_properties(t):
    """m, x_cg, I passed through the published end points: the model's end-point errors are
    removed by a correction linear in time (x_cg additive, I multiplicative) [E]."""
    m, xcg, inertia = mass_properties(t)
    ends = np.array([0.3, 161.63])
    m_e, x_e, i_e = mass_properties(ends)
    dx = np.array([XCG_PUBLISHED[0.3], XCG_PUBLISHED[161.63]]) - x_e
    ri = np.array([I_PUBLISHED[0.3], I_PUBLISHED[161.63]]) / i_e
    return m, xcg + np.interp(t, ends, dx), inertia * np.interp(t, ends, ri), (x_e, i_e)


# ---------------------------------------------------------------- beam distributions
RAMP = 0.05   # m: half-width of the linear transition between blocks (distributions are piecewise linear)


def _two_blocks(mass, xcg, a, s, b):
    """Masses of uniform blocks [a, s] and [s, b] with total `mass` and centroid `xcg`."""
    c1, c2 = (a + s) / 2, (s + b) / 2
    if not c1 < xcg < c2:
        raise ValueError(f"two_blocks: CG {xcg} outside ({c1}, {c2})")
    m2 = mass * (xcg - c1) / (c2 - c1)
    return [(a, s, mass - m2), (s, b, m2)]


def dry_blocks():
    """Uniform blocks (a, b, mass) of the dry structure along the beam [E]; engines excluded."""
    blocks = []
    sic = DRY[0]
    m_struct = sic[1] - 5 * M_F1
    x_struct = (sic[1] * dry_x(sic) + 5 * M_F1 * L_E) / m_struct
    blocks += _two_blocks(m_struct, x_struct, *S_IC_STRUCT_SPAN)
    for name, m, s, _, span, _ in DRY[1:]:
        a, b = span[0], span[1] if span[1] is not None else X_NOSE
        blocks += _two_blocks(m, sta(s), a, (a + b) / 2, b)
    return blocks


def mu_dry_distribution():
    """Stations and mu_dry (kg/m), piecewise linear, from the blocks with RAMP transitions."""
    blocks = dry_blocks()
    edges = sorted({e for a, b, _ in blocks for e in (a, b)})
    xs = [X_BEAM0]
    for e in edges[1:-1]:
        xs += [e - RAMP, e + RAMP]
    xs.append(X_NOSE)
    xs = np.array(xs)
    if np.any(np.diff(xs) <= 0):
        raise ValueError("mu_dry: block edges closer than 2 RAMP")
    # each station takes the level of the blocks it lies in (ramp points lie inside one side)
    vals = [sum(m / (b - a) for a, b, m in blocks if a - 1e-9 <= x <= b + 1e-9) for x in xs]
    return xs, np.array(vals)


# EI shape relative to the S-IC (thin-wall shells: EI ~ E pi R^3 t) [E], scaled by EI_SIC.
EI_SIC = 1.545e11    # N m^2 [E]: tuned with beam_check.py so that f1 = 1.0 Hz at 0.3 s
EI_SHAPE = [  # (x, relative EI)
    (X_BEAM0, 1.0), (sta(1541.0), 1.0),            # S-IC: 10.06 m, thick tank walls
    (sta(1541.0) + 2 * RAMP, 0.7), (sta(2519.0), 0.7),   # interstage + S-II: 10.06 m, thinner skins
    (sta(2746.5), 0.2), (sta(3258.56), 0.2),       # S-II/S-IVB flare, S-IVB + IU at 6.6 m
    (sta(3258.56) + 8.53, 0.04),                    # SLA 6.6 -> 3.9 m
    (X_NOSE - 5.7, 0.04), (X_NOSE - 5.7 + 2 * RAMP, 0.004), (X_NOSE, 0.004),   # CSM, LES tower
]


def ei_distribution():
    xs = np.array([p[0] for p in EI_SHAPE])
    return xs, EI_SIC * np.array([p[1] for p in EI_SHAPE])


def lumped_masses():
    """(name, x, mass, rotary inertia) point masses of the beam."""
    sic_other, upper_other = constants()
    # 5 F-1 at their CG; rotary inertia 5 * 8391 * 1.4^2 plus the outboard pair offsets in pitch
    # (4.62 m radius on 45-deg diagonals: 3.27 m from the axis) [E]
    lumps = [("F-1 engines (5)", -L_E, 5 * M_F1, 5 * M_F1 * 1.4**2 + 4 * M_F1 * (4.62 * math.sqrt(0.5)) ** 2)]
    for name, m, s, rad, rho in UPPER_PROP:
        lumps.append((name, sta(s), m, solid_cylinder_own_I(m, rad, rho)))
    lumps.append(("S-IC pressurant and other (first-motion part)", X_SIC_OTHER, sic_other, 0.0))
    lumps.append(("upper stack, unassigned", X_UPPER_OTHER, upper_other, 0.0))
    return lumps
