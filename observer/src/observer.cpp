#include "observer/momentum_observer.hpp"
