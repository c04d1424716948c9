/* The device part of the vector table is `__INTERRUPTS` in src/main.rs, which names its
   handlers (TIMER0, TIMER1, DefaultHandler) directly: no weak aliases are needed here. */
