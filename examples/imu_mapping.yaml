# The column mapping of imu.csv (sp7 mca examples/imu.csv --columns examples/imu_mapping.yaml)
columns: {t: Time_ms, fx: Acc_X, fy: Acc_Y, fz: Acc_Z, wx: Gyro_X, wy: Gyro_Y, wz: Gyro_Z}
units: {time: ms, acceleration: g, rate: deg/s}
frame: flu        # flu | frd
rates: body       # body | euler
mount: none       # none | flat | upright | "ROLL,PITCH,YAW"
