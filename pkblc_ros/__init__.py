"""pkblc_ros: P-KBLC and baseline trajectory-tracking laws for differential-drive robots."""

__version__ = '0.1.0'
