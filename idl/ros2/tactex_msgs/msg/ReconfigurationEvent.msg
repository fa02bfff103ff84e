# A deadlock reconfiguration (paper IV.E) starting or ending in one goal.
# header.stamp: the simulation (or hand) time of the event; header.frame_id: "world".
std_msgs/Header header
unique_identifier_msgs/UUID goal_id

uint8 SMALL_START=0
uint8 SMALL_END=1
uint8 LARGE_START=2
uint8 LARGE_END=3
uint8 kind

# The control period it happened in, and the low-pass filtered speeds that detected the deadlock [m/s].
int32 step
float64 nu_tcp
float64 nu_rcp
