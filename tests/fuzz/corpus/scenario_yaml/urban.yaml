# The paper scenario (scenarios/paper.yaml, the paper's Table I) over a
# city: three buildings and a mast (the `environment` section at the end),
# placed so that the straight path from q_I to q_F would collide and some
# links are blocked for part of the flight (issue 6).
# Schema and units: docs/scenario.md.
name: urban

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

environment:                    # issue 6: the paper's geometry in a city (docs/results.md, "Urban")
  resolution_m: 1.0             # voxel edge of the built OctoMap
  blocked_loss_db: 20.0         # extra loss of a link whose straight path crosses a building
  safety_radius_m: 5.0          # clearance the UAV keeps from every building
  boxes:
    # A tower across the straight path (70 m, above the 50 m flight level):
    # the direct line would fly through it.
    - {min_xy_m: [40.0, -15.0], max_xy_m: [70.0, 15.0], height_m: 70.0}
    # A 30 m block between the flight line and the eve disk: it shadows the
    # UAV -> eve links to the disk's south while the UAV is south of it.
    - {min_xy_m: [130.0, 35.0], max_xy_m: [190.0, 48.0], height_m: 30.0}
    # A 25 m block just east of the user: it shadows the UAV -> user link
    # once the UAV is east of the user (the BS, south-west, stays clear).
    - {min_xy_m: [105.0, 135.0], max_xy_m: [120.0, 160.0], height_m: 25.0}
  cylinders:
    # A 60 m mast just south of the line near the end.
    - {center_xy_m: [230.0, -8.0], radius_m: 6.0, height_m: 60.0}
