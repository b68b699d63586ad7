%YAML:1.0
---
# written by twin calibrate: checkerboard views through the scene's optics and sensor
image_width: 659
image_height: 494
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.1425051235981357e+02, 0., 3.2912540547533848e+02, 0.,
       7.1414166245058755e+02, 2.4645260292626239e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.2147125612023080e-01, 3.7609299509340000e-02,
       -7.6489607213983460e-05, 5.0137851717724903e-05,
       -7.6747236735894573e-03 ]
# the rail plane (world z = 0) in the camera: p_C = R p_W + t, metres
plane_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9999992338287003e-01, 7.7214130875646508e-06,
       3.9137531085938290e-04, 7.9839754706146362e-06,
       -9.9999977493215986e-01, -6.7087397160011547e-04,
       3.9137004267832256e-04, 6.7087704493055890e-04,
       -9.9999969837669467e-01 ]
plane_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -2.5388365988703027e-04, 2.0008044052680143e-01,
       1.4497256339059883e+00 ]
rms_reprojection_error_px: 4.6261657894715258e-02
plane_rms_reprojection_error_px: 2.4790157159378691e-02
views_used: 24
views_rendered: 24
board_cols: 9
board_rows: 6
board_square_m: 5.9999999999999998e-02
