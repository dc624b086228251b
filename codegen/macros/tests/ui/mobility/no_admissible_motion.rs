// Three fixed wheels whose axles do not meet in one point lock the chassis.
codegen_macros::robot! {
    robot Locked {
        params { r = 0.02, b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            front: fixed { alpha = 0, beta = 0, l = b, radius = r },
            rear: fixed { alpha = pi, beta = pi/2, l = b, radius = r },
        }
    }
}

fn main() {}
