# The paper's Table I (Kim, Gong, Kang, "Energy-efficient secure communications
# via joint optimization of UAV trajectory and movable-antenna array
# beamforming"), completed by shared/model-conventions.md.
# Schema and units: docs/scenario.md. Every key is required unless the schema
# marks it optional; unknown keys are errors.
name: paper

radio:
  frequency_hz: 28.0e+9         # f (the exponent sign keeps YAML 1.1 readers, e.g. PyYAML, from reading a string)
  noise_user_dbm: -114.0        # sigma_u^2
  noise_eve_dbm: -114.0         # sigma_e^2

base_station:
  position_m: [0.0, 0.0, 12.5]  # q_B; its z is H_B
  num_antennas: 4               # N_B, ULA along x, lambda/2 spacing
  power_w: 100.0                # P_B

jammer:                         # the UAV's movable-antenna array
  nx: 4                         # N_x
  ny: 4                         # N_y  (N_MA = nx * ny)
  power_w: 10.0                 # P_J

user:
  position_m: [100.0, 150.0, 0.0]   # q_u, on the ground

eve:
  nominal_position_m: [150.0, 100.0, 0.0]  # qe~, on the ground
  radius_m: 50.0                           # eps

path_loss:                      # exponents alpha
  bs_user: 3.5
  bs_eve: 3.5
  jammer_user: 2.8
  jammer_eve: 2.8

mission:
  start_m: [-100.0, 0.0, 50.0]  # q_I
  end_m: [300.0, 0.0, 50.0]     # q_F
  altitude_m: 50.0              # H_J
  flight_time_s: 40.0           # T
  num_slots: 40                 # N
  max_speed_mps: 15.0           # V_max

propulsion:                     # paper eq. 9 (rotary wing)
  p0_w: 125.4                   # P_0, blade profile power in hover
  p1_w: 200.0                   # P_1, induced power in hover
  u_tip_sq_m2_per_s2: 8100.0    # U_tip^2
  v0_mps: 2.5669                # v_0, mean rotor induced velocity in hover
  drag_ratio: 0.6               # r_drag, fuselage drag ratio
  air_density_kg_per_m3: 1.225  # rho
  rotor_solidity: 0.05          # S
  rotor_disc_area_m2: 0.79      # A

ma_rotation:                    # paper eq. 10
  base_power_w: 2.0             # P_base
  zeta_w_per_rad: 0.05          # zeta (about X')
  xi_w_per_rad: 0.03            # xi (about Z')
  omega_x_rad_per_s: 3.141592653589793   # optional, default pi
  omega_z_rad_per_s: 3.141592653589793   # optional, default pi
  initial_angles_rad: [0.0, 0.0, 0.0]    # optional, phi[0] = (phi_x, phi_y, phi_z)
