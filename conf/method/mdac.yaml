name: mdac
modules: [manager, steer, speed]  # M0 manager, M1 steering worker, M2 speed worker
gate: manager                     # M2 acts (and stores) only where M0's output m > 0
