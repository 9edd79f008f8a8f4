"""Named physical constants and conversions (US engine units, as JSBSim and AIR4548B use)."""

G_LBM_FT_PER_LBF_S2 = 32.174            # gc
J_FT_LBF_PER_BTU = 778.169
R_AIR_FT_LBF_PER_LBM_DEGR = 53.35       # gas constant of air (products within 0.3 % at GEXX FAR)
GAMMA_AIR = 1.4
IN2_PER_FT2 = 144.0
S_PER_H = 3600.0
DEGR_PER_K = 1.8
RANKINE_OFFSET = 459.67                 # degF -> degR
FT_PER_M = 1.0 / 0.3048
KT_PER_FT_S = 1.0 / 1.6878098571
PSF_PER_PSI = 144.0

# ISA sea level
P_SL_PSIA = 14.696
T_SL_DEGR = 518.67


def degR_to_degC(t_degR: float) -> float:
    return t_degR / DEGR_PER_K - 273.15


def degC_to_degR(t_degC: float) -> float:
    return (t_degC + 273.15) * DEGR_PER_K

# Shaft dynamics (AIR4548B Eq. 2): ndot [rpm/s] = power [Btu/s] * this / (J [slug ft^2] * n [rpm])
RPM_DOT_PER_BTU_S = J_FT_LBF_PER_BTU * (60.0 / (2.0 * 3.141592653589793)) ** 2
HP_PER_BTU_S = 1.0 / 0.7068          # 1 Btu/s = 1.4149 hp
BTU_S_PER_HP = 0.7068
