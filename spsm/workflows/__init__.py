"""Workflows above generation and evaluation: the main job (``spsm demo``) makes shapes and judges them."""
