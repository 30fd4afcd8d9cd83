"""Replication and verification suite for N. Nikraz (2008), *Sliding Mode Functional
Observers for Classes of Linear and Non-Linear Systems*.

Public API: ``replication.observers.<kind>.design(system, ...)`` and ``.conditions(system)``
for each system class, the systems of ``replication.systems``, and the errors below.
"""
from .errors import InvalidSystem, ObserverDoesNotExist, ReplicationError

__all__ = ["InvalidSystem", "ObserverDoesNotExist", "ReplicationError"]
__version__ = "0.1.0"
