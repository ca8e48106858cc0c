# A uavsec scenario (schema, units and rules: docs/scenario.md). Keys marked optional may be left
# out; unknown keys are errors. Check an edited file with: uavsec scenario check FILE
name: "my-scenario"                 # change it for your own scenario: outputs and plan files record this name

radio:
  frequency_hz: 2.8e+10             # f, carrier frequency [Hz]
  noise_user_dbm: -114              # sigma_u^2, noise power at the user [dBm]
  noise_eve_dbm: -114               # sigma_e^2, noise power at the eve [dBm]

base_station:
  position_m: [0, 0, 12.5]          # q_B, base station position; z is its height H_B > 0 [m]
  num_antennas: 4                   # N_B, antennas of the BS (ULA along x, half-wavelength spacing)
  power_w: 100                      # P_B, BS transmit power [W]

jammer:
  nx: 4                             # N_x, MA panel elements along the panel x axis
  ny: 4                             # N_y, MA panel elements along the panel y axis (N_MA = nx ny)
  power_w: 10                       # P_J, the jamming beam's power limit, ||w||^2 <= P_J [W]

user:
  position_m: [100, 150, 0]         # q_u, the legitimate user, on the ground (z = 0) [m]

eve:
  nominal_position_m: [150, 100, 0]  # qe~, the eve's estimated position, on the ground [m]
  radius_m: 50                      # eps, the eve is anywhere within this distance of the estimate [m]

path_loss:
  bs_user: 3.5                      # alpha_Bu, path-loss exponent BS -> user
  bs_eve: 3.5                       # alpha_Be, path-loss exponent BS -> eve
  jammer_user: 2.8                  # alpha_Ju, path-loss exponent UAV -> user
  jammer_eve: 2.8                   # alpha_Je, path-loss exponent UAV -> eve

mission:
  start_m: [-100, 0, 50]            # q_I, where the UAV starts; z = altitude_m [m]
  end_m: [300, 0, 50]               # q_F, where it must end; z = altitude_m [m]
  altitude_m: 50                    # H_J, the flight altitude [m]
  flight_time_s: 40                 # T, mission duration [s]
  num_slots: 40                     # N, time slots (dt = T / N)
  max_speed_mps: 15                 # V_max, speed limit [m/s]

propulsion:
  p0_w: 125.4                       # P_0, blade profile power in hover [W]
  p1_w: 200                         # P_1, induced power in hover [W]
  u_tip_sq_m2_per_s2: 8100          # U_tip^2, rotor blade tip speed squared [m^2/s^2]
  v0_mps: 2.5669                    # v_0, mean rotor induced velocity in hover [m/s]
  drag_ratio: 0.6                   # r_drag, fuselage drag ratio
  air_density_kg_per_m3: 1.225      # rho, air density [kg/m^3]
  rotor_solidity: 0.05              # S, rotor solidity
  rotor_disc_area_m2: 0.79          # A, rotor disc area [m^2]

ma_rotation:
  base_power_w: 2                   # P_base, the rotation motor's standing power [W]
  zeta_w_per_rad: 0.05              # zeta, power per radian turned about X' [W/rad]
  xi_w_per_rad: 0.03                # xi, power per radian turned about Z' [W/rad]
  omega_x_rad_per_s: 3.141592653589793  # optional: panel rate limit about X' [rad/s]
  omega_z_rad_per_s: 3.141592653589793  # optional: panel rate limit about Z' [rad/s]
  initial_angles_rad: [0, 0, 0]     # optional: phi[0] = (phi_x, phi_y, phi_z); phi_y = 0 [rad]

dynamics:
  mass_kg: 2                        # optional: UAV mass of the flight model [kg]
  max_accel_mps2: 5                 # optional: acceleration limit of the flight model [m/s^2]
  position_gain_per_s2: 1           # optional: tracking controller k_p [1/s^2]
  velocity_gain_per_s: 2            # optional: tracking controller k_d [1/s]
  gravity_mps2: 9.80665             # optional: g [m/s^2]
  rtol: 1.0e-08                     # optional: ODE relative tolerance (SUNDIALS ERKStep)
  atol: 1.0e-08                     # optional: ODE absolute tolerance

environment:
  resolution_m: 0.5
  boxes:
    - {min_xy_m: [-2000, -2000], max_xy_m: [2000, 2000], height_m: 20}
