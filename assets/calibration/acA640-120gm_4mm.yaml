%YAML:1.0
---
# written by twin calibrate: checkerboard views through the scene's optics and sensor
image_width: 659
image_height: 494
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.1423671476069455e+02, 0., 3.2905985590797513e+02, 0.,
       7.1406717391412474e+02, 2.4643644426426158e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.2275301032919043e-01, 4.6878138286262666e-02,
       -1.2742289728315698e-04, 2.0693128797697862e-05,
       -3.4537880202276133e-02 ]
# the rail plane (world z = 0) in the camera: p_C = R p_W + t, metres
plane_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9999992110451974e-01, 7.9796948211791210e-06,
       3.9714893758203247e-04, 8.2117600901937577e-06,
       -9.9999982924557529e-01, -5.8432986155009848e-04,
       3.9714420699312402e-04, 5.8433307674090891e-04,
       -9.9999975041563594e-01 ]
plane_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.0415430258512542e-04, 2.0012176330378967e-01,
       1.4494265641932562e+00 ]
rms_reprojection_error_px: 7.6154180938326793e-02
plane_rms_reprojection_error_px: 5.4169561173323721e-02
views_used: 24
views_rendered: 24
board_cols: 9
board_rows: 6
board_square_m: 5.9999999999999998e-02
