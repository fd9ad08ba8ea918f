name: double_ddpg
modules: [steer, speed]           # steering and speed modules
gate: always                      # both act and store on every step
