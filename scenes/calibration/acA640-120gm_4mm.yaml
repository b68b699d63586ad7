%YAML:1.0
---
# written by twin calibrate: checkerboard views through the scene's optics and sensor
image_width: 659
image_height: 494
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.1424835487752011e+02, 0., 3.2903709835072203e+02, 0.,
       7.1408680568610419e+02, 2.4644131958797942e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.2265547322860708e-01, 4.5777185039260426e-02,
       -1.2886625100314925e-04, 1.3498887110719708e-05,
       -3.1250087520652073e-02 ]
# the rail plane (world z = 0) in the camera: p_C = R p_W + t, metres
plane_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9999991547869882e-01, 2.4776743655243825e-06,
       4.1114043522558121e-04, 2.6889061857531462e-06,
       -9.9999986801619667e-01, -5.1377072618970677e-04,
       4.1113910800514479e-04, 5.1377178828319566e-04,
       -9.9999978350156826e-01 ]
plane_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -5.9205499399183038e-05, 2.0011742666601753e-01,
       1.4494711298389593e+00 ]
rms_reprojection_error_px: 7.6054562106963652e-02
plane_rms_reprojection_error_px: 5.4394932371649558e-02
views_used: 24
views_rendered: 24
board_cols: 9
board_rows: 6
board_square_m: 5.9999999999999998e-02
