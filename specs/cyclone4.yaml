# Cyclone-4 SINS: azimuth alignment by gyrocompassing on a stationary base.
#
# Sensor values: Table 1, column 2 of Davydov & Dudko (2017), the primary errors of
# the laser gyros (LG) and accelerometers (AC).
# Operating point: the paper does NOT state the latitude phi, alignment time T, tilt
# theta or heading psi. phi = 57 deg, T = 6 min, theta = 5 deg and psi = 0 deg were
# fitted so that the model reproduces the paper's column 3 (with g = 9.81 m/s^2,
# paper forms, quantization factor paper = sqrt(2), in-run weight 1/2).
gyroreq: 1
name: Cyclone-4 SINS alignment (paper, Table 1)
notes: >-
  Table 1 column 2 of Davydov & Dudko (2017); latitude, alignment time, tilt and
  heading were fitted to column 3, not stated by the paper.

site:
  latitude: 57 deg          # fitted, not stated by the paper
  gravity: 9.81 m/s^2

alignment:
  time: 6 min               # fitted (T = 360 s)
  max_tilt: 5 deg           # fitted
  heading: 0 deg            # fitted (psi = 0)
  configuration: three-axis

model:
  form: paper
  axes: worst
  in_run_weight: 0.5
  quantization: paper

requirement:
  azimuth: 3 arcmin
  combine: rss
  sigma: 1

sensors:
  gyro:
    bias_repeatability: 0.01 deg/h
    in_run_bias: 0.01 deg/h
    scale_factor: 10 ppm
    misalignment: 15 arcsec
    quantization: 0.5 arcsec
    random_walk: 0.001 deg/sqrt(h)
  accel:
    bias_repeatability: 1e-3 m/s^2
    in_run_bias: 3e-4 m/s^2
    scale_factor: 100 ppm
    misalignment: 15 arcsec
    quantization: 1e-4 m/s

# Table 1, column 3 as printed: the report says row by row which ones the model
# reproduces (within the printed rounding). The pulse-value row of the
# accelerometers ("<= 1''10^-3") is not legible enough to compare and is left out.
reference:
  source: Davydov & Dudko (2017), Table 1, column 3
  azimuth_error:
    gyro.bias_repeatability: 4.2 arcmin
    gyro.in_run_bias: 2.1 arcmin
    gyro.scale_factor: 0.05 arcmin
    gyro.misalignment: 0.4 arcmin
    gyro.quantization: 0.8 arcmin
    gyro.random_walk: 1.3 arcmin
    accel.bias_repeatability: 0.5 arcmin
    accel.in_run_bias: 0.07 arcmin
    accel.scale_factor: 0.05 arcmin
    accel.misalignment: {value: 1, unit: arcsec, bound: upper}

technology:                 # the paper's laser gyros (LG); its accelerometers' type is not stated
  gyro: RLG
