//! State estimation for the Switchblade robot (arriving with issue 4).
#![no_std]
