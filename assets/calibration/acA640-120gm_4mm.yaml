%YAML:1.0
---
# written by twin calibrate: checkerboard views through the scene's optics and sensor
image_width: 659
image_height: 494
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.1424821156841233e+02, 0., 3.2903684080776867e+02, 0.,
       7.1408635793065059e+02, 2.4643943850664348e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.2264643929975561e-01, 4.5675781482119385e-02,
       -1.2971345809124617e-04, 1.3615904031551752e-05,
       -3.1052079809650170e-02 ]
# the rail plane (world z = 0) in the camera: p_C = R p_W + t, metres
plane_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9999991539930355e-01, 2.4775978582945183e-06,
       4.1133349886415929e-04, 2.6900105547555043e-06,
       -9.9999986666166651e-01, -5.1640043864537542e-04,
       4.1133216458501520e-04, 5.1640150144899202e-04,
       -9.9999978206764606e-01 ]
plane_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -5.8683797572599294e-05, 2.0012127079225295e-01,
       1.4494703397794328e+00 ]
rms_reprojection_error_px: 7.6055318637639091e-02
plane_rms_reprojection_error_px: 5.4388729716728458e-02
views_used: 24
views_rendered: 24
board_cols: 9
board_rows: 6
board_square_m: 5.9999999999999998e-02
