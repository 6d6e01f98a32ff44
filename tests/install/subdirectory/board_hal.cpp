// The consumer project's own `hal` library (a stand-in for a vendor HAL).
int board_hal_version() { return 1; }
