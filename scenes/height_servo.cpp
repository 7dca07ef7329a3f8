// The Lees-Edwards height servo.
#include "height_servo.hpp"

#include <algorithm>
#include <cmath>

namespace dem2d {

double HeightServo::responseTime() const {
    return std::max(settings_.responseTime, c_minimumResponseSteps * settings_.dt);
}

double HeightServo::update(double sigmaZZ) {
    // relative pressure error (> 0: over-pressed, expand); a strain e changes sigma_zz / P by at most
    // ~ (k_n / P) e, so this rate corrects an error in responseTime() or longer
    const double mismatch = -sigmaZZ / settings_.targetPressure - 1;
    const double rate = mismatch / (settings_.knOverP * responseTime());
    ++steps_;
    if (std::abs(rate) >= settings_.maxRate) {
        ++saturated_;
        return std::copysign(settings_.maxRate, rate);
    }
    return rate;
}

}  // namespace dem2d
