# A home that changes, for `./esni up --params src/esni_bringup/config/changing_home.yaml`
# (or any launch that takes a params file): the sim's household moves movable objects and
# opens and closes doors while the robot works. Every change is on /esni/sim/events.
sim:
  ros__parameters:
    changes:
      enabled: true
      seed: 0
      move_rate: 0.004     # P(a person moves an object) per step: about every 2 minutes
      door_rate: 0.002     # P(a random door closes or opens) per step
      reopen_rate: 0.02    # P(a door closed by chance opens again) per step: shut ~25 s
      tick_period: 0.5     # the household goes on while the robot stands still [s]
commander:
  ros__parameters:
    doors:
      wait: 30.0           # how long the commander waits at a closed door [s]
