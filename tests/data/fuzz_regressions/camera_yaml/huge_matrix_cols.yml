%YAML:1.0
---
image_width: 640
imag'e_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols:技技技技技技技技技技技技技技技技技技技技技技技技技技技技 3
   dt: d
   data: [ 5.2e+02, 0., 3.195e+02, 0., 5.2e+02, 2.395e+02, 0., 0., 1. ]
????????????distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 1.e-01, -2.e-01, 0., 0., 5.e-02 ]
