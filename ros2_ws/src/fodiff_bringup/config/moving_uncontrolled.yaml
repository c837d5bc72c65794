# fodiff scenario 'moving_uncontrolled': generated from fodiff_core.scenario.PRESETS
# by fodiff_core.scenario.export_presets; edit the presets, not this file.
/**:
  ros__parameters:
    field:
      alpha: 0.7  # order of the tempered Caputo derivative (eq. 10), 1
      lam: 1.0  # tempering parameter lambda (eq. 10), 1/s
      k: 0.01  # diffusion coefficient (eq. 10), length^2/s^alpha
      dt: 0.004  # time step, s
      nx: 30  # grid subdivisions along x (sensors: nx-1 per row)
      ny: 30  # grid subdivisions along y (sensors: ny-1 per column)
      boundary:
        left:
          kind: "neumann"  # wall condition (section 5.1)
          p1: 0.0  # Neumann/Robin constant P1, concentration per length
          p2: 0.0  # Robin coefficient P2, 1 per length
          value: 0.0  # Dirichlet value, concentration (amount per area)
        right:
          kind: "neumann"  # wall condition (section 5.1)
          p1: 0.0  # Neumann/Robin constant P1, concentration per length
          p2: 0.0  # Robin coefficient P2, 1 per length
          value: 0.0  # Dirichlet value, concentration (amount per area)
        bottom:
          kind: "neumann"  # wall condition (section 5.1)
          p1: 0.0  # Neumann/Robin constant P1, concentration per length
          p2: 0.0  # Robin coefficient P2, 1 per length
          value: 0.0  # Dirichlet value, concentration (amount per area)
        top:
          kind: "neumann"  # wall condition (section 5.1)
          p1: 0.0  # Neumann/Robin constant P1, concentration per length
          p2: 0.0  # Robin coefficient P2, 1 per length
          value: 0.0  # Dirichlet value, concentration (amount per area)
      history: "soe"  # tempered derivative: L1 with full history or sum of exponentials, or Oustaloup's filter (section 5.1)
      soe_tolerance: 1.0e-09  # relative kernel error of the SOE history, 1
      oustaloup_band: [0.001, 1000.0]  # band [w_low, w_high] of the field's Oustaloup filter (field.history: oustaloup), rad/s, 0 < w_low < w_high
      oustaloup_order: 11  # zero/pole pairs of the field's Oustaloup filter
      spray_shape: "gaussian"  # spray footprint g of eq. (10), unit integral
      spray_sigma: 0.05  # standard deviation of the gaussian footprint, length
      spray_radius: 0.05  # radius of the disc footprint, length
      clip_negative: true  # clip phi at 0 after each step (the clipped amount is reported as wasted)
      initial: ""  # phi at t = 0, concentration: empty = 0; an expression of x and y (numbers, + - * / **, pi, e, abs, arctan, cos, cosh, exp, log, sin, sinh, sqrt, tan, tanh), e.g. '2.0*exp(-((x-0.5)**2+(y-0.5)**2)/0.01)'; or a .npy file of shape (ny+1, nx+1), a relative path from the working directory
    source:
      kind: "moving"  # point source at (x, y), on the circle of eq. (29), or none
      amplitude: 20.0  # source strength at t = 0, amount/s
      rate: 1.0  # decay rate of the strength, 1/s
      x: 0.8  # static source x, length
      y: 0.2  # static source y, length
      cx: 0.5  # moving source: circle centre x (eq. 29), length
      cy: 0.2  # moving source: circle centre y (eq. 29), length
      radius: 0.3  # moving source: circle radius (eq. 29), length
      period: 50.0  # moving source: period of one turn (eq. 29), s
      extra: ""  # more point sources, besides source.kind's: a YAML list of maps with the keys kind (static or moving), amplitude, rate, x, y, cx, cy, radius, period (left out: the defaults above), e.g. '[{kind: static, x: 0.2, y: 0.7, amplitude: 10.0}]'
    control:
      enabled: false  # move and spray the robots (false: uncontrolled run)
      t_on: 1.0  # time control starts (section 5.2), s
      cvt_period: 0.2  # period of the centroid (Lloyd) refresh, s
      unit: "nodal"  # controller input: nodal amount h^2 phi or density phi
      integral_method: "trapezoid"  # RL integrals of eqs. (20), (26): product trapezoid, Grunwald-Letnikov or Oustaloup's filter (section 5.1)
      oustaloup_band: [0.001, 500.0]  # band [w_low, w_high] of the controllers' Oustaloup filter (control.integral_method: oustaloup), rad/s, 0 < w_low < w_high < pi/field.dt
      oustaloup_order: 11  # zero/pole pairs of the controllers' Oustaloup filter
    motion:
      order: "second"  # robot dynamics: second order l'' = u (eq. 17) or first order l' = u
      hv: 1.0  # viscous coefficient h_v (eq. 18), 1/s
      hp: 9.0  # proportional gain h_p (eq. 20), 1/s^2
      hi: 1.0  # integral gain h_i (eq. 20), 1/s^(2+beta)
      beta: 0.9  # order of the motion integral (eq. 20), 1
      form: "plain"  # motion law: plain (eq. 20) or scaled by the cell mass (eq. 23)
      max_speed: 0.0  # speed limit h_vel (eq. 15), length/s; 0 = unlimited
      max_accel: 0.0  # acceleration limit h_acc (eq. 15), length/s^2; 0 = unlimited
      path: "cvt"  # motion: closed-loop towards the cell centroid (eq. 20), or open-loop along motion.waypoints, a circle (eq. 29, motion.circle_*) or a line (motion.line_*)
      waypoints: ""  # open-loop path: rows 't, x0, y0, x1, y1, ...' (one point per robot) separated by ';', times increasing from > 0 s, linear between, from robots.initial_positions at t = 0
      circle_cx: 0.5  # circle path: centre x (eq. 29), length
      circle_cy: 0.2  # circle path: centre y (eq. 29), length
      circle_radius: 0.3  # circle path: radius (eq. 29), length; robot i starts at the angle 2 pi i / robots.count
      circle_period: 50.0  # circle path: period of one counter-clockwise turn (eq. 29), s
      line_vx: 0.0  # line path: velocity x from robots.initial_positions, length/s
      line_vy: 0.0  # line path: velocity y from robots.initial_positions, length/s
      law: "fopi"  # motion law: fopi (eq. 20), pi (beta = 1), p (h_i = 0), or a class 'module.path:ClassName' importable from PYTHONPATH (docs/core_api.md)
      law_params: ""  # the motion law class's own parameters, 'name=number, ...'; built-ins: none
    spray:
      hpr: 10.0  # proportional spray gain h_pr (eq. 26), 1/s
      hir: 10.0  # integral spray gain h_ir (eq. 26), 1/s^(1+gamma)
      gamma: 0.5  # order of the spray integral (eq. 26), 1
      capacity: 0.0  # neutraliser each robot carries, amount; 0 = unlimited
      law: "fopi"  # spray law: fopi (eq. 26), pi (gamma = 1), p (h_ir = 0), or a class 'module.path:ClassName' importable from PYTHONPATH (docs/core_api.md)
      law_params: ""  # the spray law class's own parameters, 'name=number, ...'; built-ins: none
    coverage:
      sensing_radius: 0.25  # sensing radius r_i of the spray law's mean (section 4.5), length
    sensing:
      network_x: 0  # sensors per row of the network; network_x + 1 must divide field.nx; 0 = every interior node (field.nx - 1)
      network_y: 0  # sensors per column of the network; network_y + 1 must divide field.ny; 0 = every interior node (field.ny - 1)
      noise_std: 0.0  # standard deviation of the Gaussian noise on every sensor reading, concentration (amount per area); 0 = exact readings
      noise_seed: 0  # seed of the sensor noise (with the step number)
      onboard: "off"  # spray law's reading: off (network mean, section 4.5), the robot's own, of the PDE grid's nodes whatever the network: at its position (point, bilinear) or their mean over a disc footprint
      onboard_radius: 0.05  # radius of the onboard footprint, length (no node inside: the point reading)
    robots:
      count: 4  # number of robots m
      initial_positions: [0.33, 0.33, 0.33, 0.66, 0.66, 0.33, 0.66, 0.66]  # initial positions x0, y0, x1, y1, ... inside the unit square, length
    run:
      name: "moving_uncontrolled"  # scenario name written to results
      duration: 6.0  # simulated time T (section 5.2), s
