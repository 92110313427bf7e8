"""MCAP recording in rosbag2's form: schemas, writer, reader, run files."""
