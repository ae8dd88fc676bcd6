# AprilGrid printed by fgc tag-sheet (vision/calibration.h board format; lengths in m)
target_type: aprilgrid
tagCols: 6
tagRows: 6
tagSize: 0.024
tagSpacing: 0.3
startId: 0
family: tag36h11
