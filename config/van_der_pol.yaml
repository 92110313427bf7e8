# Example A: chaotic forced van der Pol oscillator (22)-(25), the paper's gains.
# Plant sign corrected (doc/paper.md): v'' - mu (1 - v^2) v' + v = u + q cos(omega t).
/**:
  ros__parameters:
    sample_period_ns: 1000000     # 1 kHz
    duration: 60.0

/**/plant_simulator:
  ros__parameters:
    plant: van_der_pol
    initial_state: [1.0, 1.0]     # x(0) = [v, v']
    substeps: 4
    parameters:
      mu: 5.0
      q: 5.0                      # unknown to the controller
      omega: 2.463

/**/reference_generator:
  ros__parameters:
    reference: none               # regulation to the origin

/**/adaptive_controller:
  ros__parameters:
    structure: van_der_pol        # F = [x2, x1^2 x2], w_bar = cos(omega t) I_2
    parameters:
      omega: 2.463
      disturbance_dim: 2          # theta1 = [0, q], D0 = I_2, as in the paper
    A_c: [0.0, 1.0, -1.0, -0.8]   # (24), beta = 0.8
    R: [0.005, 12.5]              # diag
    B0: [0.0, 1.0]
    D0: [1.0, 0.0, 0.0, 1.0]
    Y: [1.0]                      # 1 I_2
    Z: [0.5]                      # 0.5 I_2
    P1: [100.0, 25.0]             # diag
