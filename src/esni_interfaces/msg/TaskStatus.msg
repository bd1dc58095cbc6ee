# Progress of one command through the commander, published at every change.

uint8 ACCEPTED=1    # parsed and queued
uint8 STARTED=2     # execution began
uint8 RUNNING=3     # a basic task began (step_index, current_step)
uint8 SUCCEEDED=4   # every basic task done
uint8 FAILED=5      # a basic task failed (message names it and why)
uint8 CANCELED=6    # stopped by the user
uint8 REFUSED=7     # not understood, the queue was full, or the room named is not known
                    # surely (message says why)
uint8 ASKING=8      # waiting for the user to confirm (message is the question); not final

std_msgs/Header header
uint32 task_id       # increasing id of the command, starting at 1
string command       # the command text
uint8 state          # one of the constants above (esni_core.codes.TaskState)
uint32 step_index    # index of the current basic task, from 0
uint32 step_count    # number of basic tasks in the plan
string current_step  # e.g. "pickup(banana)"; empty outside RUNNING
string message       # what happened, for the user
uint32 robot_steps   # grid steps moved for this task so far [steps]
