"""The executor's teardown order: shut down before the nodes are destroyed, so their handles go with them."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation
from std_msgs.msg import String

from egress_msgs_py.ros_node import executor_for
from egress_supervisor import launch

RCLError = rclpy_implementation.RCLError


def test_leaving_the_executor_block_destroys_the_subscriptions_of_its_nodes():
    with launch.ros_context() as (ctx, _env):
        node = rclpy.create_node("teardown_probe", context=ctx)
        sub = node.create_subscription(String, "teardown_probe", lambda _m: None, 10)
        pub = node.create_publisher(String, "teardown_probe", 10)
        with executor_for([node], ctx) as executor:
            pub.publish(String(data="x"))
            for _ in range(5):
                executor.spin_once(timeout_sec=0.01)
            assert sub.handle.get_topic_name() == "/teardown_probe"
        # held in use by an executor that is still up, the handle would outlive destroy_node and be
        # finalised only when the executor is collected, after the context is gone
        with pytest.raises(RCLError, match="subscription pointer is invalid"):
            sub.handle.get_topic_name()
        assert executor.get_nodes() == []
