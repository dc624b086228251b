codegen_macros::robot! {
    robot Diff {
        params { r = 0.02, b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = r },
        }
        body { mass = 0.5, inertia = 5e-4 }
        friction { mu_k = 0.05, mu_s = 0.04, mu_v = 0.1, c_s = 20, normal = 4.9 }
    }
}

fn main() {}
