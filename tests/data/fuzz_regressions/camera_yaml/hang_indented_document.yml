%YAML:1.2camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
  ncv-mrows:atrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.1, -0.2, 0.05 ]
tvec: !!opencv-matrix
   rows: 3
   co!!openc   data: [ 0.5, 0.1, 8. ]
