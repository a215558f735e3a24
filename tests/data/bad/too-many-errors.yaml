# Rule: at most 50 problems are printed, then a note counts the rest
vehicle:
  mass: 1500 kg
  yaw_inertia: 2500 kg*m^2
  cg_to_front_axle: 1.2 m
  cg_to_rear_axle: 1.5 m
  unknown_00: 1
  unknown_01: 1
  unknown_02: 1
  unknown_03: 1
  unknown_04: 1
  unknown_05: 1
  unknown_06: 1
  unknown_07: 1
  unknown_08: 1
  unknown_09: 1
  unknown_10: 1
  unknown_11: 1
  unknown_12: 1
  unknown_13: 1
  unknown_14: 1
  unknown_15: 1
  unknown_16: 1
  unknown_17: 1
  unknown_18: 1
  unknown_19: 1
  unknown_20: 1
  unknown_21: 1
  unknown_22: 1
  unknown_23: 1
  unknown_24: 1
  unknown_25: 1
  unknown_26: 1
  unknown_27: 1
  unknown_28: 1
  unknown_29: 1
  unknown_30: 1
  unknown_31: 1
  unknown_32: 1
  unknown_33: 1
  unknown_34: 1
  unknown_35: 1
  unknown_36: 1
  unknown_37: 1
  unknown_38: 1
  unknown_39: 1
  unknown_40: 1
  unknown_41: 1
  unknown_42: 1
  unknown_43: 1
  unknown_44: 1
  unknown_45: 1
  unknown_46: 1
  unknown_47: 1
  unknown_48: 1
  unknown_49: 1
  unknown_50: 1
  unknown_51: 1
  unknown_52: 1
  unknown_53: 1
  unknown_54: 1
front:
  axle_cornering_stiffness: 100 kN/rad
rear:
  axle_cornering_stiffness: 100 kN/rad
