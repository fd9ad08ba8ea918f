name: ddpg
modules: [steer]                  # one steering module
gate: none                        # no speed actions: the speed stays v0
