"""The ROS-free interface: the command vocabulary and its checks, shared by every layer."""
