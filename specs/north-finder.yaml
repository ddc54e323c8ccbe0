# A north finder from a 1 deg/h-class tactical FOG: one gyro and one accelerometer turned
# about the vertical between 0 and 180 deg (10 s per turn), 150 min in all, 45 deg N, 3'.
# The run-to-run bias that makes one position hopeless cancels; the angle random walk
# then sets the time. `gyroreq report specs/north-finder.yaml --solve-for alignment.positions`
# compares 1, 2 and 4 positions (turns counted) and picks the quickest.
gyroreq: 1
name: Tactical FOG north finder (2 positions, 45 deg N)
site:
  latitude: 45 deg
alignment:
  time: 150 min
  max_tilt: 0.5 deg
  heading: worst
  configuration: single-axis
  positions: 2
  index_time: 10 s
requirement:
  azimuth: 3 arcmin
sensors:
  gyro:
    bias_repeatability: 1 deg/h
    random_walk: 0.01 deg/sqrt(h)
  accel:
    bias_repeatability: 100 ug
