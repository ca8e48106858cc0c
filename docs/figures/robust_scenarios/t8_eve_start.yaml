name: "t8_eve_start"
radio:
  frequency_hz: 28000000000
  noise_user_dbm: -114
  noise_eve_dbm: -114
base_station:
  position_m: [0, 0, 12.5]
  num_antennas: 4
  power_w: 100
jammer:
  nx: 4
  ny: 4
  power_w: 10
user:
  position_m: [100, 150, 0]
eve:
  nominal_position_m: [-60, 40, 0]
  radius_m: 30
path_loss:
  bs_user: 3.5
  bs_eve: 3.5
  jammer_user: 2.7999999999999998
  jammer_eve: 2.7999999999999998
mission:
  start_m: [-100, 0, 50]
  end_m: [300, 0, 50]
  altitude_m: 50
  flight_time_s: 40
  num_slots: 40
  max_speed_mps: 15
propulsion:
  p0_w: 125.40000000000001
  p1_w: 200
  u_tip_sq_m2_per_s2: 8100
  v0_mps: 2.5669
  drag_ratio: 0.59999999999999998
  air_density_kg_per_m3: 1.2250000000000001
  rotor_solidity: 0.050000000000000003
  rotor_disc_area_m2: 0.79000000000000004
ma_rotation:
  base_power_w: 2
  zeta_w_per_rad: 0.050000000000000003
  xi_w_per_rad: 0.029999999999999999
  omega_x_rad_per_s: 3.1415926535897931
  omega_z_rad_per_s: 3.1415926535897931
  initial_angles_rad: [0, 0, 0]
dynamics:
  mass_kg: 2
  max_accel_mps2: 5
  position_gain_per_s2: 1
  velocity_gain_per_s: 2
  gravity_mps2: 9.8066499999999994
  rtol: 1e-08
  atol: 1e-08
environment:
  resolution_m: 1
  blocked_loss_db: 20
  loss_db_per_m: 0
  safety_radius_m: 5
  map_file: ""
  boxes:
    []
  cylinders:
    []
