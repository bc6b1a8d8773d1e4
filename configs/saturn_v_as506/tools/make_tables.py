#!/usr/bin/python3
"""Writes configs/saturn_v_as506/trajectory.csv and configs/saturn_v_as506.toml.

Deterministic: everything comes from ../sources/ (copies of the shared CSVs, with their headers)
and the constants in as506.py (each quoted with grade and source). Run:
    /usr/bin/python3 configs/saturn_v_as506/tools/make_tables.py
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import as506 as A  # noqa: E402

OUT_DIR = os.path.join(A.HERE, "..")
TOML_PATH = os.path.join(A.HERE, "..", "..", "saturn_v_as506.toml")
CSV_REL = "saturn_v_as506/trajectory.csv"
XI1 = 1.8412   # first root of J1'(x) = 0
R_SII_SURFACE = 3.84   # m, S-II LOX free-surface radius [D] (sheet section 4.3)
SII_SLOSH_MASS = 30000.0   # kg [E] placeholder, 5-10 % of the liquid (sheet section 4.3)
SII_SLOSH_X = A.sta(1900.0)   # m [E] (sheet section 4.3)


def check_us76():
    """US-1976 against sheet section 8: sea level, and each layer base (at its geopotential height)."""
    t, p, rho, a = A.us76(0.0)
    assert abs(rho - 1.2250) < 5e-5 and abs(a - 340.29) < 5e-3, (rho, a)
    for hb, _, tb, pb in A._LAYERS:
        z = A.R0_GEOPOT * hb / (A.R0_GEOPOT - hb)
        t, p, _, _ = A.us76(z)
        assert abs(t - tb) < 1e-6 and abs(p / pb - 1) < 2e-6, (hb, t, p)
    t, p, _, _ = A.us76(A.R0_GEOPOT * 84852.0 / (A.R0_GEOPOT - 84852.0))
    assert abs(t - 186.946) < 1e-3 and abs(p / 0.3733836 - 1) < 1e-5, (t, p)


def time_grid():
    """0.1-s grid from first motion to OECO (contains 66.3, 83.0, 135.2), plus 161.63."""
    return np.append(np.arange(3, 1617) / 10.0, A.T_OECO)


def node_times():
    """Data Program output times: every 1 s, 0.5 s from 70 to 95 s and 128 to 142 s, 0.25 s
    around max q (81-85 s) and CECO (134-137 s), plus the events."""
    s = set(np.round(np.arange(1.0, 161.01, 1.0), 2))
    s |= set(np.round(np.arange(70.0, 95.01, 0.5), 2)) | set(np.round(np.arange(128.0, 142.01, 0.5), 2))
    s |= set(np.round(np.arange(81.0, 85.01, 0.25), 2)) | set(np.round(np.arange(134.0, 137.01, 0.25), 2))
    s |= {0.3, 66.3, 83.0, 135.2, 161.63}
    return sorted(s)


def compute():
    t = time_grid()
    alt, v = A.trajectory(t)
    rho, a, p = A.launch_day_air(alt)
    q = 0.5 * rho * v * v
    mach = v / a
    f, f_c = A.thrust(t), A.control_thrust(t)
    d = A.drag(mach, q, alt)
    m, xcg, inertia, _ = A.corrected_mass_properties(t)
    rp1, lox, sii = A.tank_contents(t)
    cna, xcp = A.aero(mach)
    u_t = (f - d) / m
    omega_s3 = np.sqrt(u_t * XI1 / R_SII_SURFACE)
    return dict(t=t, altitude=alt, V=v, mach=mach, q=q, rho=rho, a_sound=a, chi_c=A.tilt_command(t),
                F=f, F_c=f_c, D=d, m=m, I=inertia, x_cg=xcg, m_rp1_sic=rp1, m_lox_sic=lox,
                m_lox_sii=sii, C_Nalpha=cna, x_cp=xcp, U_t=u_t, omega_s3=omega_s3)


CSV_HEADER = """\
# Saturn V class (AS-506 based) reference trajectory and vehicle tables, S-IC flight.
# NOT flight data: a data set built from public AS-506 (Apollo 11) documents; see
# docs/saturn-v-reference.md. Written by tools/make_tables.py from sources/ (do not edit).
# Grades (saturn-v-as506-data.md section 0): E and R are PLACEHOLDERS.
# t          s       range time (first motion 0.3 s, OECO 161.63 s)
# altitude   m       [D] above the pad, Fischer-1960 ellipsoid, from PFT Table B-II (Boeing D5-15560-6)
# V          m/s     [D] Earth-relative speed (PFT B-II space-fixed minus Omega x r), no wind
# mach       1       [E] V / a, a = US-1976 x launch-day sound-speed factor (Mach 1 at 66.3 s, FER T4-1)
# q          Pa      [E] 0.5 rho V^2, rho = US-1976 x effective launch-day density factor fitted to
#                        FER Fig. 4-4 [P-fig] and max q 35.2 kPa at 83.0 s (FER Table 4-1) [P]
# rho        kg/m^3  [E] effective launch-day density;  a_sound  m/s  [E] sound speed
# chi_c      rad     [D] pitch command from the launch vertical, AS-506 tilt reconstruction (S1, M)
# F          N       [P-fig] stage thrust, FER Fig. 5-3 reconstructed curve (digitised by S1)
# F_c        N       [D] 4/5 F (five engines) before 134.0 s, F (four outboard) after 136.5 s
# D          N       [E] axial force C_Af(M) q S + F_Ab (D5-15796-1 flight-evaluated model)
# m          kg      [E] FER Table 20-1 at 0.3, 135.2, 161.63 s [P], linear propellant flow between
# I          kg m^2  [E] pitch inertia about the CG, lumped model through FER Table 20-10 end points [P]
# x_cg       m       [E] CG above the gimbal plane, lumped model through FER Table 20-10 end points [P]
# m_rp1_sic, m_lox_sic, m_lox_sii  kg  [E] tank column liquid (FER Table 5-2 points [P], linear
#                        between; S-IC LOX column also carries the GOX/pressurant gained)
# C_Nalpha   1/rad   [E] REF504 Fig. 3-3 [P-fig] at the [E] Mach; x_cp m [E] REF504 Fig. 3-4 x 10.058 m
# U_t        m/s^2   [E] (F - D)/m;  omega_s3  rad/s  [E] S-II LOX slosh, sqrt(U_t 1.8412 / 3.84 m)
"""


def write_csv(cols):
    names = list(cols)
    fmt = {"t": "{:.2f}", "mach": "{:.5f}", "chi_c": "{:.7f}", "rho": "{:.6g}", "C_Nalpha": "{:.5f}",
           "U_t": "{:.5f}", "omega_s3": "{:.5f}", "x_cg": "{:.5f}", "x_cp": "{:.4f}", "a_sound": "{:.3f}"}
    with open(os.path.join(OUT_DIR, "trajectory.csv"), "w") as f:
        f.write(CSV_HEADER)
        f.write(",".join(names) + "\n")
        for i in range(len(cols["t"])):
            f.write(",".join(fmt.get(n, "{:.6g}" if n == "I" else "{:.3f}").format(cols[n][i])
                             for n in names) + "\n")


def fl(x):
    return repr(float(x))


def arr(xs, per_line=8, indent="    "):
    xs = [f"{float(x):.6g}" for x in xs]
    lines = [", ".join(xs[i:i + per_line]) for i in range(0, len(xs), per_line)]
    return "[\n" + ",\n".join(indent + ln for ln in lines) + ",\n]"


def ftab(units, column, source, grade):
    return (f'{{ units = "{units}", file = "{CSV_REL}", time_column = "t", column = "{column}", '
            f'provenance = {{ source = "{source}", grade = "{grade}" }} }}')


def const_tab(units, value, source, grade):
    return (f'{{ units = "{units}", t = [0.3], value = [{fl(value)}], '
            f'provenance = {{ source = "{source}", grade = "{grade}" }} }}')


def write_toml():
    b_lox, b_rp1 = A.sic_column_bottoms()
    b_sii = A.sii_lox_bottom()
    x_mu, mu = A.mu_dry_distribution()
    x_ei, ei = A.ei_distribution()
    lumps = "\n".join(
        f'[[bending.lumped]]\nname = "{n}"\nx = {{ value = {x:.4f}, units = "m" }}\n'
        f'mass = {{ value = {m:.1f}, units = "kg" }}\ninertia = {{ value = {j:.5g}, units = "kg m^2" }}\n'
        for n, x, m, j in A.lumped_masses())
    x_iu = (A.sta(3222.56) + A.sta(3258.56)) / 2
    nodes = node_times()
    text = f'''# Saturn V class (AS-506 based): lvsim's default vehicle, S-IC flight (0.3 - 161.63 s).
# NOT flight data. Built from public AS-506 (Apollo 11) documents graded in
# shared/reference/saturn-v-as506-data.md; choices and placeholders: docs/saturn-v-reference.md.
# GENERATED by saturn_v_as506/tools/make_tables.py (do not edit by hand; edit the script).
# Grades: P published, P-fig digitised figure, S secondary, D derived, E estimate, R unverified.
# E and R are PLACEHOLDERS, to be replaced when primary data are obtained.
# x: metres forward of the F-1 gimbal plane (STA 100): x = (STA - 100) * 0.0254.
# Items the format gives no provenance field carry it in a comment (tank geometry, lumped masses,
# sensors, bending-moment station).

name = "Saturn V class (AS-506 based)"
# every 1 s; 0.5 s over 70-95 s and 128-142 s; 0.25 s over 81-85 s (max q) and 134-137 s (CECO);
# events 0.3 (first motion), 66.3 (Mach 1), 83.0 (max q), 135.2 (CECO), 161.63 (OECO)
nodes = {arr(nodes, 10, "  ")}

[tables]
F = {ftab("N", "F", "FER AS-506 Fig. 5-3 reconstructed stage thrust, digitised by contefranz/ullage", "P-fig")}
F_c = {ftab("N", "F_c", "4/5 F before CECO, F after (four outboard F-1); linear over the 134.0-136.5 s tail-off", "D")}
D = {ftab("N", "D", "D5-15796-1 axial force C_Af(M) q S + F_Ab(h), at the E Mach and q", "E")}
m = {ftab("kg", "m", "FER Table 20-1 at 0.3, 135.2, 161.63 s (P); linear propellant flow between", "E")}
I = {ftab("kg m^2", "I", "lumped model (FER Table 20-10 dry rows, propellant columns) through the FER Table 20-10 end points", "E")}
x_cg = {ftab("m", "x_cg", "lumped model through the FER Table 20-10 end points 27.74 m, 43.91 m", "E")}
q = {ftab("Pa", "q", "PFT Table B-II V, US-1976 x launch-day density factor fitted to FER Fig. 4-4 and Table 4-1", "E")}
V = {ftab("m/s", "V", "PFT Table B-II (Boeing D5-15560-6) minus Earth rotation; no wind", "D")}
mach = {ftab("1", "mach", "V / (US-1976 a x launch-day factor), Mach 1 at 66.3 s (FER Table 4-1)", "E")}
altitude = {ftab("m", "altitude", "PFT Table B-II, height above the pad (Fischer-1960 ellipsoid)", "D")}
chi_c = {ftab("rad", "chi_c", "AS-506 tilt reconstruction (contefranz/ullage fit of PFT and FER Fig. 11-1, grade M)", "D")}

[engines]
# m_E: MSFC F-1 sign 18,500 lb [S]; l_E, I_E: estimates (Rocketdyne R-3896-1 unread) [E];
# x_E: gimbal plane [P]; omega_E, zeta_E: the seed's actuator zero pair s^2 + 5.35 s + 2547 [D].
n_E = 4
m_E = {{ value = {fl(A.M_F1)}, units = "kg" }}
l_E = {{ value = {fl(A.L_E)}, units = "m" }}
I_E = {{ value = {fl(A.I_E)}, units = "kg m^2" }}
x_E = {{ value = 0.0, units = "m" }}
zeta_E = {{ value = {5.35 / (2 * math.sqrt(2547.0)):.5f}, units = "1" }}
omega_E = {{ value = {math.sqrt(2547.0):.4f}, units = "rad/s" }}
provenance = {{ source = "m_E heroicrelics.org MSFC sign (S); l_E, I_E estimates (E); omega_E, zeta_E from the seed actuator A(s) (D)", grade = "E" }}

# Tank geometry (no provenance field in the format): radius 198 in [P] (outer skin); densities [R];
# column bottoms [D] so that the first-motion centroids are the FER overall liquid centroids
# (S-IC LOX STA 1130.2, RP-1 STA 470.6, lines included; S-II LOX STA 1836, S1 grade L);
# length = bottom to the tank top (S-IC RP-1 STA 742, S-IC LOX STA 1480, S-II LOX x 47.8 m) [E].
[[tanks]]
name = "S-IC RP-1"
radius = {{ value = {fl(A.R_BODY)}, units = "m" }}
bottom = {{ value = {b_rp1:.4f}, units = "m" }}
length = {{ value = {A.sta(742.0) - b_rp1:.4f}, units = "m" }}
density = {{ value = {fl(A.RHO_RP1)}, units = "kg/m^3" }}
liquid_mass = {ftab("kg", "m_rp1_sic", "FER Table 5-2 RP-1 on board at 0.3, 135.2, 161.63 s (P), linear between", "E")}

[[tanks]]
name = "S-IC LOX"
radius = {{ value = {fl(A.R_BODY)}, units = "m" }}
bottom = {{ value = {b_lox:.4f}, units = "m" }}
length = {{ value = {A.sta(1480.0) - b_lox:.4f}, units = "m" }}
density = {{ value = {fl(A.RHO_LOX)}, units = "kg/m^3" }}
liquid_mass = {ftab("kg", "m_lox_sic", "FER Table 5-2 LOX on board (P), linear between, plus GOX/pressurant gain closing FER Table 20-1", "E")}

[[tanks]]
name = "S-II LOX"
radius = {{ value = {fl(A.R_BODY)}, units = "m" }}
bottom = {{ value = {b_sii:.4f}, units = "m" }}
length = {{ value = {47.8 - b_sii:.4f}, units = "m" }}
density = {{ value = {fl(A.RHO_LOX)}, units = "kg/m^3" }}
liquid_mass = {const_tab("kg", A.SII_LOX[0], "FER Table 20-1 S-II LOX loaded (does not drain in S-IC flight)", "P")}

[[slosh]]
name = "S-IC fuel"
model = "cylinder"
tank = "S-IC RP-1"
zeta_s = {const_tab("1", 0.015, "baffled tank, sheet section 4.3 range 0.01-0.02", "E")}

[[slosh]]
name = "S-IC LOX"
model = "cylinder"
tank = "S-IC LOX"
zeta_s = {const_tab("1", 0.015, "baffled tank, sheet section 4.3 range 0.01-0.02", "E")}

[[slosh]]
name = "S-II LOX"
model = "direct"
m_s = {const_tab("kg", SII_SLOSH_MASS, "placeholder 5-10 % of 371.5 t in a 90 % full spheroid, sheet section 4.3", "E")}
x_s = {const_tab("m", SII_SLOSH_X, "near the free surface, STA 1900, sheet section 4.3", "E")}
omega_s = {ftab("rad/s", "omega_s3", "deep-cylinder formula at the 3.84 m free-surface radius, sqrt(U_t 1.8412 / r_s), sheet section 4.3", "E")}
zeta_s = {const_tab("1", 0.005, "unbaffled S-II LOX, sheet section 4.3", "E")}

# Beam: mu_dry = FER Table 20-10 dry rows (engines lumped) spread as two uniform blocks per row
# keeping each row's mass and CG [E]; EI = thin-shell shape (S-IC 1, S-II 0.7, S-IVB/IU 0.2,
# CSM 0.04, LES 0.004) x {A.EI_SIC:.3g} N m^2 [E], the scale tuned so that f1 = 1.0 Hz at 0.3 s
# (tools/beam_check.py). Tank liquid is added by lvsim from [[tanks]].
[bending]
model = "beam"
elements = 120
zeta_b = [0.005, 0.005, 0.005]
provenance = {{ source = "mu_dry from FER Table 20-10 rows (P) spread (E); EI estimate tuned to f1 = 1 Hz at liftoff (EL, S); zeta_b customary 0.5 % (R)", grade = "E" }}
mu_dry = {{ x = {arr(x_mu, 6)}, value = {arr(mu, 6)}, x_units = "m", units = "kg/m" }}
EI = {{ x = {arr(x_ei, 6)}, value = {arr(ei, 6)}, x_units = "m", units = "N m^2" }}

# Lumped masses (no provenance field): F-1 x5 at x = -l_E [S]/[E]; upper-stage propellants FER
# Table 20-1 masses [P] at S1 centroids (M/L), rotary inertia of solid columns [D]; the S-IC
# pressurant/other and the unassigned upper-stack masses close FER Tables 20-1/20-9 [D], their
# stations are estimates [E].
{lumps}
[aero]
S_A = {{ value = {fl(A.S_A)}, units = "m^2" }}
model = "point"
C_Nalpha = {ftab("1/rad", "C_Nalpha", "REF504 Fig. 3-3 (TM X-53517 design curve, P-fig) at the E Mach", "E")}
x_cp = {ftab("m", "x_cp", "REF504 Fig. 3-4 calibers x 10.058 m forward of STA 100 (P-fig) at the E Mach", "E")}
provenance = {{ source = "REF504 Figs 3-3, 3-4 digitised by contefranz/ullage; S-IC flight configuration with LES", grade = "P-fig" }}

# Sensors (no provenance field): ST-124-M3 platform and control rate gyros in the IU,
# STA 3222.56-3258.56 [P]; exact stations GAP, mid-IU used [E]. Saturn V flew no load-relief
# accelerometer (g2 = 0, EL/TN D-5869 [S]); x_a is set at the IU as a placeholder [E].
[sensors]
x_a = {{ value = {x_iu:.4f}, units = "m" }}
x_G = {{ value = {x_iu:.4f}, units = "m" }}
x_RG = {{ value = {x_iu:.4f}, units = "m" }}

# Bending-moment station (no provenance field): the S-IC/S-II separation plane, STA 1564 [P]
# (FER-501 section 12.2.3), the stage interface just above the S-IC forward skirt.
[bending_moment]
station = {{ value = {A.sta(1564.0):.4f}, units = "m" }}
model = "computed"
'''
    with open(TOML_PATH, "w") as f:
        f.write(text)


def main():
    check_us76()
    cols = compute()
    write_csv(cols)
    write_toml()
    _, _, _, (xe, ie) = A.corrected_mass_properties(np.array([0.3]))
    print("model end points (0.3, 161.63 s) before correction: x_cg", np.round(xe, 3), "m, I", ie, "kg m^2")


if __name__ == "__main__":
    main()
